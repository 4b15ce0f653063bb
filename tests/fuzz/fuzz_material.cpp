// rockcut: libFuzzer target for the material file parser (parse_material), built with
// clang 14 by tests/fuzz/run.sh; seeded with the shipped materials/.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "setup/material_io.hpp"

// Any input must parse or throw std::runtime_error; a parsed one holds finite values.
extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  rockcut::SpecimenSpec spec;
  rockcut::CalibrationRecord rec;
  rockcut::Material m;
  try {
    m = rockcut::parse_material(text, "fuzz.toml", &spec, &rec);
  } catch (const std::runtime_error&) {
    return 0;
  }
  for (double v : {m.density, m.kn, m.ks, m.mu, m.tn_mean, m.ts_mean, spec.rmin, spec.rmax,
                   spec.porosity, spec.width, spec.height, spec.diameter, spec.kn})
    if (!std::isfinite(v)) std::abort();
  if (!(m.kn > 0 && m.ks > 0 && spec.rmin > 0 && spec.rmax >= spec.rmin)) std::abort();
  return 0;
}
