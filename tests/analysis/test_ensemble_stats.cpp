// rockcut: the ensemble statistics against analytical results: the bootstrap interval of a
// difference of means against the normal one, its coverage over synthetic ensembles, the
// textbook seed count, the pooled ratio resampled as pairs, and the verdicts.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>

#include "analysis/ensemble_stats.hpp"

using namespace rockcut;

namespace {

SeedSample normal_sample(std::mt19937_64& rng, double mean, double sigma, int n) {
  std::normal_distribution<double> d(mean, sigma);
  SeedSample s;
  for (int k = 0; k < n; ++k) s.num.push_back(d(rng));
  return s;
}

// Values with exactly the given mean and sample standard deviation (n >= 2).
SeedSample exact_sample(double mean, double sd, int n) {
  SeedSample s;
  const double scale = std::sqrt(double(n) * (n + 1) / 12.0);  // sd of 0, 1, .., n-1
  for (int k = 0; k < n; ++k) s.num.push_back(mean + sd * (k - 0.5 * (n - 1)) / scale);
  return s;
}

}  // namespace

TEST(EnsembleStats, QuantilesAreTheTextbooksValues) {
  EXPECT_NEAR(normal_quantile(0.975), 1.959964, 1e-6);
  EXPECT_NEAR(normal_quantile(0.8), 0.841621, 1e-6);
  EXPECT_NEAR(normal_quantile(0.001), -3.090232, 1e-6);  // the tail branch
  EXPECT_NEAR(normal_quantile(0.5), 0.0, 1e-12);
  EXPECT_NEAR(student_t_975(1), 12.706205, 1e-6);
  EXPECT_NEAR(student_t_975(4), 2.776445, 1e-6);
  EXPECT_NEAR(student_t_975(31), 2.039513, 1e-5);  // the expansion past the table
  EXPECT_NEAR(student_t_975(60), 2.000298, 1e-5);
  EXPECT_NEAR(student_t_975(120), 1.979930, 1e-5);
}

// n = 2 (1.96 + 0.8416)^2 sigma^2 / delta^2: 62.8 -> 63 for a half-sigma effect.
TEST(EnsembleStats, SeedsForPowerIsTheNormalApproximation) {
  EXPECT_EQ(seeds_for_power(1.0, 0.5), 63.0);
  EXPECT_EQ(seeds_for_power(2.0, 1.0), 63.0);  // only sigma / delta counts
  EXPECT_EQ(seeds_for_power(1.0, -0.5), 63.0);
  EXPECT_EQ(seeds_for_power(1.0, 1.0), 16.0);  // 15.7
  EXPECT_TRUE(std::isinf(seeds_for_power(1.0, 0.0)));
  EXPECT_EQ(seeds_for_power(0.0, 1.0), 2.0);  // at least two, to see a spread
}

TEST(EnsembleStats, BootstrapWidthIsTheNormalIntervalsForLargeGroups) {
  std::mt19937_64 rng(7);
  const int n1 = 60, n2 = 40;
  const SeedSample a = normal_sample(rng, 10.0, 1.0, n1), b = normal_sample(rng, 11.0, 2.0, n2);
  const Effect e = compare_groups({a}, {b});
  const double s1 = sample_sd(a), s2 = sample_sd(b);
  const double width = 2 * 1.959964 * std::sqrt(s1 * s1 / n1 + s2 * s2 / n2);
  EXPECT_NEAR(e.diff_ci.hi - e.diff_ci.lo, width, 0.04 * width);
  EXPECT_NEAR(0.5 * (e.diff_ci.hi + e.diff_ci.lo), e.diff, 0.05 * width);
  EXPECT_DOUBLE_EQ(e.diff, sample_statistic(b) - sample_statistic(a));
  EXPECT_EQ(e.resamples, 10000);
  EXPECT_EQ(e.verdict, Verdict::kGrows) << e.diff_ci.lo << " " << e.diff_ci.hi;
  EXPECT_NEAR(e.rel, e.diff / e.ref, 1e-12);
  EXPECT_TRUE(e.rel_ci.contains(e.rel));
}

// Over 200 synthetic ensembles of 20 seeds a group, the 95 % interval holds the true
// difference about 95 % of the time (the percentile bootstrap runs a little short).
TEST(EnsembleStats, IntervalCoversTheTrueDifference) {
  std::mt19937_64 rng(11);
  BootstrapOptions o;
  o.resamples = 2000;
  int covered = 0;
  const int repeats = 200;
  for (int k = 0; k < repeats; ++k) {
    const SeedSample a = normal_sample(rng, 5.0, 1.0, 20), b = normal_sample(rng, 5.5, 1.5, 20);
    o.seed = 1000 + k;
    if (compare_groups({a}, {b}, o).diff_ci.contains(0.5)) ++covered;
  }
  EXPECT_GE(covered, int(0.90 * repeats));
  EXPECT_LE(covered, int(0.99 * repeats));
}

TEST(EnsembleStats, SameSeedSameInterval) {
  std::mt19937_64 rng(3);
  const SeedGroup a = {normal_sample(rng, 1, 0.3, 20)}, b = {normal_sample(rng, 1.5, 0.3, 20)};
  const Effect x = compare_groups(a, b), y = compare_groups(a, b);
  EXPECT_EQ(x.diff_ci.lo, y.diff_ci.lo);
  EXPECT_EQ(x.diff_ci.hi, y.diff_ci.hi);
  BootstrapOptions other;
  other.seed = 99;
  EXPECT_NE(compare_groups(a, b, other).diff_ci.lo, x.diff_ci.lo);
}

// Ten cracks on 1 mm2 twice and on 28 mm2 once: the pool is 30 / 30 = 1, the mean of the
// ratios 6.8. A resample pools its draws again, so it can only take the values
// 30 / (a + 28 (3 - a)) for a = 0..3 draws of the small cuts: 0.357, 0.526, 1, 10.
TEST(EnsembleStats, PooledRatioResamplesPairsAndPoolsThemAgain) {
  const SeedSample s{{10, 10, 10}, {1, 1, 28}};
  EXPECT_DOUBLE_EQ(sample_statistic(s), 1.0);
  const std::set<double> possible = {30.0 / 84, 30.0 / 57, 1.0, 10.0};
  for (double v : bootstrap_statistics({s})) {
    bool found = false;
    for (double p : possible) found = found || std::abs(v - p) < 1e-12;
    ASSERT_TRUE(found) << v;
  }
  // The first-order spread: residuals 9, 9, -18 over the mean area 10.
  EXPECT_NEAR(sample_sd(s), std::sqrt((81 + 81 + 324) / 2.0) / 10.0, 1e-12);
  EXPECT_TRUE(std::isnan(sample_statistic(SeedSample{{1, 2}, {0, 0}})));
}

// A group of several cases weighs each case equally and resamples within each case.
TEST(EnsembleStats, GroupIsTheMeanOfItsCases) {
  const SeedGroup g = {exact_sample(10, 1, 4), exact_sample(20, 1, 6)};
  EXPECT_NEAR(group_statistic(g), 15.0, 1e-12);
  const SeedGroup h = {exact_sample(16, 1, 5)};
  const Effect e = compare_groups(g, h);
  EXPECT_EQ(e.n_ref, 4);  // the fewest seeds of a case
  EXPECT_EQ(e.n_other, 5);
  // One seed's spread for the group: sqrt(1 + 1) / 2; pooled with h's 1 by 3 and 4 dof.
  EXPECT_NEAR(e.sigma_pooled, std::sqrt((3 * 0.5 + 4 * 1.0) / 7), 1e-12);
}

TEST(EnsembleStats, Verdicts) {
  // 5 seeds, sd 0.1: a change of 1 on 10 is resolved either way.
  const SeedGroup ref = {exact_sample(10, 0.1, 5)};
  EXPECT_EQ(compare_groups(ref, {exact_sample(11, 0.1, 5)}).verdict, Verdict::kGrows);
  const Effect falls = compare_groups(ref, {exact_sample(9, 0.1, 5)});
  EXPECT_EQ(falls.verdict, Verdict::kFalls);
  EXPECT_EQ(verdict_text(falls), "falls");
  EXPECT_LT(falls.rel_ci.hi, 0);
  EXPECT_NEAR(falls.rel, -0.1, 1e-12);
  // No change and a tight interval: the effect is bounded, by the interval's far end.
  const Effect none = compare_groups(ref, {exact_sample(10, 0.1, 5)});
  EXPECT_EQ(none.verdict, Verdict::kNoEffect);
  EXPECT_GT(none.bound, 0);
  EXPECT_LT(none.bound, 0.02);
  EXPECT_NEAR(none.bound,
              std::max(std::abs(none.diff_ci.lo), std::abs(none.diff_ci.hi)) / std::abs(none.ref),
              1e-12);
  EXPECT_EQ(verdict_text(none).rfind("no effect larger than ", 0), 0u) << verdict_text(none);
  EXPECT_TRUE(std::isinf(none.seeds_needed));
  // No change but a wide interval (sd 3 on 10): nothing can be said.
  const Effect wide = compare_groups({exact_sample(10, 3, 5)}, {exact_sample(10, 3, 5)});
  EXPECT_EQ(wide.verdict, Verdict::kUnresolved);
  // A real change hidden in noise: unresolved, and many seeds needed.
  const Effect hidden = compare_groups({exact_sample(10, 3, 5)}, {exact_sample(11, 3, 5)});
  EXPECT_EQ(hidden.verdict, Verdict::kUnresolved);
  EXPECT_EQ(hidden.seeds_needed, seeds_for_power(3, 1));
  EXPECT_GT(hidden.seeds_needed, 100);
  // One seed has no spread to resample: never resolved, however large the change.
  const Effect one = compare_groups({SeedSample{{10}, {}}}, {SeedSample{{20}, {}}});
  EXPECT_EQ(one.verdict, Verdict::kUnresolved);
  EXPECT_EQ(verdict_text(one), "unresolved (one seed)");
  // Two seeds resample to three values; the interval runs far too short for a verdict.
  const Effect two = compare_groups({exact_sample(10, 0.1, 2)}, {exact_sample(11, 0.1, 2)});
  EXPECT_GT(two.diff_ci.lo, 0);
  EXPECT_EQ(two.verdict, Verdict::kUnresolved);
  EXPECT_EQ(verdict_text(two), "unresolved (2 seeds a case, a verdict needs 3)");
  BootstrapOptions lenient;
  lenient.min_seeds = 2;
  EXPECT_EQ(compare_groups({exact_sample(10, 0.1, 2)}, {exact_sample(11, 0.1, 2)}, lenient).verdict,
            Verdict::kGrows);
  EXPECT_FALSE(compare_groups({SeedSample{}}, ref).ok);
}
