// rockcut: the observables of a linear cutting test over a cut long enough for several
// chips: the successive peaks of the cutting force, the mean force over the cut and the
// peak-to-mean ratio, and the chips' sizes. Pure functions of a force history and of the
// fragments; no simulation code.
#pragma once
#include <nlohmann/json.hpp>
#include <vector>

#include "analysis/fragments.hpp"

namespace rockcut {

// A peak is a local maximum of F_c that the force then leaves by falling at least
// `drop` times the peak (the load drop of a chip coming off). Hysteresis: after a peak
// the search for the next starts once the force has climbed `drop` times the last peak
// above the lowest force since. Peaks under `min_fraction` of the largest F_c are
// noise of the approach, not chips, and are skipped.
struct PeakOptions {
  double drop = 0.5;
  double min_fraction = 0.25;
};

struct ForcePeak {
  double at = 0;     // penetration of the peak [m]
  double force = 0;  // F_c [N]
};

// The peaks of fc (sampled at the increasing positions x) in order; a last maximum the
// history ends on, without the drop after it, is not a peak. Throws
// std::invalid_argument when the two lengths differ or an option is outside (0, 1).
std::vector<ForcePeak> force_peaks(const std::vector<double>& x, const std::vector<double>& fc,
                                   const PeakOptions& o = {});

struct LongCutResult {
  std::vector<ForcePeak> peaks;
  double mean_force = 0;            // the cut's distance-average F_c (work / travel) [N]
  double mean_peak = 0;             // the mean of the peaks [N]; NaN without a peak
  double peak_to_mean = 0;          // mean_peak / mean_force; NaN without a peak or force
  double mean_peak_spacing = 0;     // mean distance between successive peaks [m]; NaN under 2
  std::vector<double> chip_areas;   // of the fragments counted as chips, largest first [m^2]
  std::vector<double> chip_ferets;  // their largest distances across [m], in the same order
  double chip_min_area = 0;         // the smallest fragment counted as a chip [m^2]
};

// A fragment is a chip when its area is at least chip_area_over_h2 * h^2 (h the cut
// depth): it keeps the crushed grains and stray clusters of a few discs out of the count.
LongCutResult long_cut_result(const std::vector<double>& x, const std::vector<double>& fc,
                              double mean_force, const std::vector<Fragment>& fragments,
                              double cut_depth, double chip_area_over_h2 = 0.05,
                              const PeakOptions& o = {});

// The summary's `long_cut` object: mm and N, NaN as null.
nlohmann::json to_json(const LongCutResult& r);

}  // namespace rockcut
