// rockcut: libFuzzer target for the checkpoint parser and its structural checks
// (parse_checkpoint, check_model), built with clang 14 by tests/fuzz/run.sh. The checksum
// of every input is recomputed before it is parsed, so that mutations reach the sections
// and the checks as a crafted file would, not only the checksum test. With
// ROCKCUT_FUZZ_SEED=PATH it writes a small valid checkpoint there and exits: run.sh seeds
// the corpus with it, so the seed always follows the current format.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <string>

#include "io/checkpoint.hpp"
#include "tests/support/small_model.hpp"

using rockcut::Model;

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  if (const char* seed = std::getenv("ROCKCUT_FUZZ_SEED")) {
    const Model m = rockcut::test::small_model();
    nlohmann::json driver = {{"steps", 2}};
    std::ofstream(seed, std::ios::binary)
        << rockcut::checkpoint_bytes(m, driver, "scene = \"cut\"\ntitle = \"seed\"\n");
    std::exit(0);
  }
  return 0;
}

// Any input must parse or throw std::runtime_error; a parsed one must write and parse
// back to the same state. Anything else (a crash, another exception, a sanitizer
// report) is a finding.
extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::string bytes(reinterpret_cast<const char*>(data), size);
  if (bytes.size() >= 24) {
    const uint64_t sum = rockcut::checksum64(bytes.data(), bytes.size() - 8);
    std::memcpy(&bytes[bytes.size() - 8], &sum, 8);
  }
  Model m;
  nlohmann::json driver;
  std::string scene;
  try {
    rockcut::parse_checkpoint(bytes, "fuzz.bin", m, driver, scene);
  } catch (const std::runtime_error&) {
    return 0;
  }
  Model again;
  nlohmann::json driver2;
  std::string scene2;
  rockcut::parse_checkpoint(rockcut::checkpoint_bytes(m, driver, scene), "again.bin", again,
                            driver2, scene2);
  if (rockcut::model_hash(again) != rockcut::model_hash(m) || scene2 != scene || driver2 != driver)
    std::abort();
  return 0;
}
