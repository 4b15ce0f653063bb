// rockcut: successive force peaks, peak-to-mean ratio and chip sizes of a long cut.
#include "analysis/force_peaks.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace rockcut {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

nlohmann::json num_or_null(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json();
}

}  // namespace

std::vector<ForcePeak> force_peaks(const std::vector<double>& x, const std::vector<double>& fc,
                                   const PeakOptions& o) {
  if (x.size() != fc.size())
    throw std::invalid_argument("force_peaks: " + std::to_string(x.size()) + " positions for " +
                                std::to_string(fc.size()) + " forces");
  if (!(o.drop > 0 && o.drop < 1) || !(o.min_fraction >= 0 && o.min_fraction < 1))
    throw std::invalid_argument("force_peaks: drop must lie in (0, 1), min_fraction in [0, 1)");
  double top = 0;
  for (double f : fc)
    if (std::isfinite(f)) top = std::max(top, f);
  const double floor = o.min_fraction * top;
  std::vector<ForcePeak> out;
  // Rising: track the maximum until the force falls `drop` below it. Falling: track the
  // minimum until the force climbs `drop` times the last peak above it.
  bool rising = true;
  ForcePeak best{0, -std::numeric_limits<double>::infinity()};
  double low = std::numeric_limits<double>::infinity(), last = 0;
  for (size_t i = 0; i < fc.size(); ++i) {
    const double f = fc[i];
    if (!std::isfinite(f)) continue;
    if (rising) {
      if (f > best.force) best = {x[i], f};
      if (best.force >= floor && best.force > 0 && f <= (1 - o.drop) * best.force) {
        out.push_back(best);
        last = best.force, rising = false, low = f;
      }
    } else {
      low = std::min(low, f);
      if (f >= low + o.drop * last) rising = true, best = {x[i], f};
    }
  }
  return out;
}

LongCutResult long_cut_result(const std::vector<double>& x, const std::vector<double>& fc,
                              double mean_force, const std::vector<Fragment>& fragments,
                              double cut_depth, double chip_area_over_h2, const PeakOptions& o) {
  LongCutResult r;
  r.peaks = force_peaks(x, fc, o);
  r.mean_force = mean_force;
  r.mean_peak = kNaN;
  if (!r.peaks.empty()) {
    double s = 0;
    for (const auto& p : r.peaks) s += p.force;
    r.mean_peak = s / double(r.peaks.size());
  }
  r.peak_to_mean = mean_force > 0 ? r.mean_peak / mean_force : kNaN;
  r.mean_peak_spacing = r.peaks.size() >= 2
                            ? (r.peaks.back().at - r.peaks.front().at) / double(r.peaks.size() - 1)
                            : kNaN;
  r.chip_min_area = chip_area_over_h2 * cut_depth * cut_depth;
  std::vector<Fragment> chips;
  for (const auto& f : fragments)
    if (f.area >= r.chip_min_area) chips.push_back(f);
  std::sort(chips.begin(), chips.end(),
            [](const Fragment& a, const Fragment& b) { return a.area > b.area; });
  for (const auto& f : chips) r.chip_areas.push_back(f.area), r.chip_ferets.push_back(f.feret);
  return r;
}

nlohmann::json to_json(const LongCutResult& r) {
  nlohmann::json at = nlohmann::json::array(), f = nlohmann::json::array();
  for (const auto& p : r.peaks) at.push_back(p.at * 1e3), f.push_back(p.force);
  nlohmann::json areas = nlohmann::json::array(), ferets = nlohmann::json::array();
  for (double a : r.chip_areas) areas.push_back(a * 1e6);
  for (double l : r.chip_ferets) ferets.push_back(l * 1e3);
  return {{"peaks", r.peaks.size()},
          {"peak_penetration_mm", at},
          {"peak_force_N", f},
          {"mean_peak_force_N", num_or_null(r.mean_peak)},
          {"mean_force_N", num_or_null(r.mean_force)},
          {"peak_to_mean", num_or_null(r.peak_to_mean)},
          {"mean_peak_spacing_mm", num_or_null(r.mean_peak_spacing * 1e3)},
          {"chips", r.chip_areas.size()},
          {"chip_area_mm2", areas},
          {"chip_feret_mm", ferets},
          {"chip_min_area_mm2", r.chip_min_area * 1e6}};
}

}  // namespace rockcut
