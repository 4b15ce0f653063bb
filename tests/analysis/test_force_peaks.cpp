// rockcut: tests of the long cut's force peaks and chip sizes on force curves whose
// peaks and mean are known in closed form.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "analysis/force_peaks.hpp"

using namespace rockcut;

namespace {

// A sawtooth of period L and height A: F rises linearly to A and drops to 0, the load
// cycle of successive chips. Sampled every dx from 0 to n_periods * L.
struct Saw {
  std::vector<double> x, f;
  Saw(double A, double L, double n_periods, double dx, double ripple = 0) {
    const int m = int(std::lround(L / dx)), n = int(std::lround(n_periods * m));
    for (int i = 0; i <= n; ++i) {
      const double phase = double(i % m) / m;  // integers: no rounding at the drops
      x.push_back(i * dx);
      // A ripple of period 3 dx, well under the drop, must not split a peak.
      f.push_back(A * phase + ripple * A * std::sin(2 * M_PI * i / 3.0));
    }
  }
};

}  // namespace

TEST(ForcePeaks, SawtoothGivesOnePeakPerPeriodAtItsTop) {
  const double A = 1e6, L = 10e-3, dx = 0.01e-3;
  const Saw s(A, L, 3.5, dx);
  const auto p = force_peaks(s.x, s.f);
  ASSERT_EQ(p.size(), 3u);  // the half period at the end has no drop yet
  for (size_t k = 0; k < p.size(); ++k) {
    EXPECT_NEAR(p[k].at, (k + 1) * L - dx, 1e-9) << k;
    EXPECT_NEAR(p[k].force, A * (1 - dx / L), 1e-6 * A) << k;
  }
}

TEST(ForcePeaks, RippleUnderTheDropDoesNotSplitAPeak) {
  const Saw s(1e6, 10e-3, 4.0, 0.01e-3, 0.05);
  EXPECT_EQ(force_peaks(s.x, s.f).size(), 4u);  // the fourth drop is the last sample
}

TEST(ForcePeaks, ARisingCurveAndApproachNoiseHaveNoPeak) {
  std::vector<double> x, f;
  for (int i = 0; i < 100; ++i) x.push_back(i * 1e-5), f.push_back(i * 10.0);
  EXPECT_TRUE(force_peaks(x, f).empty());
  // Noise of 1 % of the largest force that drops to zero: under min_fraction, skipped.
  for (int i = 0; i < 100; ++i) f[i] = i < 50 ? (i % 2 ? 10.0 : 0.0) : 1000.0 - 20 * (i - 50);
  const auto p = force_peaks(x, f);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_DOUBLE_EQ(p[0].force, 1000.0);
}

TEST(ForcePeaks, BadInputThrows) {
  EXPECT_THROW(force_peaks({0, 1}, {1}), std::invalid_argument);
  EXPECT_THROW(force_peaks({0}, {1}, PeakOptions{1.0, 0.25}), std::invalid_argument);
  EXPECT_THROW(force_peaks({0}, {1}, PeakOptions{0.5, -0.1}), std::invalid_argument);
}

TEST(LongCut, PeakToMeanOfASawtoothIsTwo) {
  // Whole periods: the sawtooth's distance average is A / 2 and every peak is ~A.
  const double A = 2e5, L = 8e-3, dx = 0.01e-3;
  const Saw s(A, L, 5.0, dx);
  double work = 0;
  for (size_t i = 1; i < s.x.size(); ++i) work += 0.5 * (s.f[i] + s.f[i - 1]) * dx;
  const double mean = work / s.x.back();
  const LongCutResult r = long_cut_result(s.x, s.f, mean, {}, 15e-3);
  ASSERT_EQ(r.peaks.size(), 5u);  // the fifth drop is the last sample
  EXPECT_NEAR(r.peak_to_mean, 2.0, 2e-2);
  EXPECT_NEAR(r.mean_peak_spacing, L, 1e-9);
  EXPECT_TRUE(r.chip_areas.empty());
}

TEST(LongCut, ChipsAreTheFragmentsOfAtLeastTheShareOfHSquared) {
  const double h = 10e-3;  // chips need 0.05 h^2 = 5 mm^2
  std::vector<Fragment> fr(3);
  fr[0].area = 4.9e-6, fr[1].area = 30e-6, fr[2].area = 5.0e-6;
  fr[1].feret = 9e-3, fr[2].feret = 3e-3;
  const LongCutResult r = long_cut_result({0, 1}, {0, 0}, 0, fr, h);
  ASSERT_EQ(r.chip_areas.size(), 2u);
  EXPECT_DOUBLE_EQ(r.chip_areas[0], 30e-6);
  EXPECT_DOUBLE_EQ(r.chip_ferets[1], 3e-3);
  EXPECT_TRUE(std::isnan(r.peak_to_mean));  // no force, no ratio
  const auto j = to_json(r);
  EXPECT_EQ(j["chips"], 2);
  EXPECT_TRUE(j["peak_to_mean"].is_null());
  EXPECT_NEAR(j["chip_min_area_mm2"].get<double>(), 5.0, 1e-12);
}
