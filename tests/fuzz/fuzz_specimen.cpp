// rockcut: libFuzzer target for the specimen file parser and its checks (parse_specimen,
// check_specimen), built with clang 14 by tests/fuzz/run.sh. Version-1 seeds (no hashes)
// let mutations reach every check of the discs; version-2 seeds the hash lines.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <string>

#include "setup/specimen.hpp"

// A 4 x 4 grid of 0.5 mm discs in a 4 mm square: small, and check_specimen accepts it.
// With ROCKCUT_FUZZ_SEED=PATH it is written there (the current format) and the run ends.
extern "C" int LLVMFuzzerInitialize(int*, char***) {
  if (const char* seed = std::getenv("ROCKCUT_FUZZ_SEED")) {
    rockcut::Specimen s;
    s.spec.width = s.spec.height = 0.004;
    s.spec.rmin = 0.4e-3;
    s.spec.rmax = 0.6e-3;
    s.seed = 7;
    for (int a = 0; a < 4; ++a)
      for (int b = 0; b < 4; ++b) {
        s.x.push_back(0.5e-3 + 1e-3 * a);
        s.y.push_back(0.5e-3 + 1e-3 * b);
        s.r.push_back(0.5e-3);
      }
    std::ofstream(seed, std::ios::binary) << rockcut::specimen_text(s);
    std::exit(0);
  }
  return 0;
}

// Any input must parse or throw std::runtime_error; a parsed one must write a file that
// parses back to the same discs.
extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  rockcut::Specimen s;
  try {
    s = rockcut::parse_specimen(text, "fuzz.txt");
  } catch (const std::runtime_error&) {
    return 0;
  }
  const rockcut::Specimen t = rockcut::parse_specimen(rockcut::specimen_text(s), "again.txt");
  if (t.x != s.x || t.y != s.y || t.r != s.r || t.seed != s.seed ||
      rockcut::specimen_recipe_hash(t.spec, t.seed) != t.recipe_hash)
    std::abort();
  return 0;
}
