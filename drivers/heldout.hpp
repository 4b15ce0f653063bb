// rockcut: a calibrated material checked on specimen seeds that no calibration used.
// A calibration fits its own seeds (it keeps the best iteration on them), so its report
// says how well it fits those; the held-out means say what a new specimen will give.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "analysis/ensemble_stats.hpp"
#include "drivers/calibrate.hpp"

namespace rockcut {

// One macro property over the held-out seeds against its target.
struct HeldOutProperty {
  std::string name, unit;      // e.g. "UCS", "MPa"
  double scale = 1;            // SI value * scale = the value in unit
  std::vector<double> values;  // one per seed [SI]
  double target = 0;           // [SI]
  double mean = 0, sd = 0;
  Interval ci;           // 95 % t interval of the mean [SI]
  double error = 0;      // relative (mean / target - 1), or absolute for nu
  double tolerance = 0;  // on |error|
  bool relative = true;
  bool met = false;  // |error| <= tolerance
};

struct HeldOutResult {
  std::vector<uint64_t> seeds;
  std::vector<HeldOutProperty> props;  // UCS, tensile, E, nu
  bool met = false;                    // every property
  double seconds = 0;
  std::vector<std::string> log;  // one line per seed
};

// The held-out tolerances: UCS, sigma_t and E within 5 % of the target, nu within 0.02.
constexpr double kHeldOutRelTol = 0.05, kHeldOutNuTol = 0.02;

// The statistics of measured values (one Macro-like row per seed: ucs, tensile, E, nu).
HeldOutResult held_out_stats(const std::vector<std::vector<double>>& per_seed,
                             const CalibrationTarget& t, const std::vector<uint64_t>& seeds);

// Runs a UCS and a Brazilian test of `m` on each seed (specimens from `o`'s specs,
// o.threads side by side) and returns their statistics. Throws when a seed is among
// `fitted` (then it is not held out) or a run fails.
HeldOutResult held_out_check(const Material& m, const CalibrationTarget& t,
                             const CalibrationOptions& o, const std::vector<uint64_t>& seeds,
                             const std::vector<uint64_t>& fitted);

// Markdown: each property's held-out mean, interval and error against its tolerance.
std::string held_out_markdown(const HeldOutResult& r, const std::string& material,
                              const std::vector<uint64_t>& fitted);

}  // namespace rockcut
