// rockcut: statistics over ensembles of seeds: the difference of two groups' means with a
// percentile bootstrap interval over the seeds, the seeds a two-sided test would need to
// resolve it, and a verdict that says "no effect" only when the interval is tight.
// No simulation code: the values are whatever the runs' summaries held, one per seed.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace rockcut {

// One case's values, one per seed. Without den the case's statistic is the mean of num;
// with den (paired with num) it is the pooled ratio sum(num) / sum(den), and a resample
// draws (num, den) pairs and pools them again: the per-seed ratios are not the samples.
struct SeedSample {
  std::vector<double> num;
  std::vector<double> den;
  bool pooled() const { return !den.empty(); }
  size_t size() const { return num.size(); }
};

// A group is one case or several (e.g. rocks 1 and 2); its statistic is the mean of its
// cases' statistics, so each case weighs the same whatever its seed count, and a resample
// draws seeds within each case.
using SeedGroup = std::vector<SeedSample>;

// The case's statistic (NaN when it has no seed, or a pooled ratio with sum(den) <= 0).
double sample_statistic(const SeedSample& s);
double group_statistic(const SeedGroup& g);
// The spread of one seed about the case's statistic: the sample standard deviation, or for
// a pooled ratio R its first-order equivalent sqrt(sum (num - R den)^2 / (N - 1)) / mean(den).
// 0 for one seed.
double sample_sd(const SeedSample& s);

struct Interval {
  double lo = 0, hi = 0;
  bool contains(double v) const { return lo <= v && v <= hi; }
  double half_width() const { return 0.5 * (hi - lo); }
};

struct BootstrapOptions {
  int resamples = 10000;
  uint64_t seed = 20220522;  // fixed, so that a report reads the same every time it is made
  double level = 0.95;
  double alpha = 0.05, power = 0.8;  // of the test whose seed count is reported
  double tight = 0.10;               // "no effect" needs a half-width below this * |reference|
  // A verdict needs this many seeds a case: the percentile interval of a mean of 2 seeds
  // holds the truth about 68 % of the time, of 3 about 82 % (normal scatter, simulated).
  int min_seeds = 3;
};

// The group statistic recomputed on `resamples` resamples of the seeds (those that give a
// finite value), in draw order; for tests and for intervals of other statistics.
std::vector<double> bootstrap_statistics(const SeedGroup& g, const BootstrapOptions& o = {});
// The (1 - level) / 2 and (1 + level) / 2 quantiles of v (linear interpolation); v is sorted.
Interval percentile_interval(std::vector<double> v, double level);

enum class Verdict { kGrows, kFalls, kNoEffect, kUnresolved };

// The effect of going from `ref` to `other`: other - ref.
struct Effect {
  double ref = 0, other = 0;   // the groups' statistics
  double diff = 0;             // other - ref
  Interval diff_ci;            // percentile bootstrap over the seeds
  double rel = 0;              // diff / ref (NaN when ref is 0)
  Interval rel_ci;             // of diff / ref, each resample its own ratio
  int n_ref = 0, n_other = 0;  // seeds per case (the fewest in the group)
  double sigma_pooled = 0;     // per-seed standard deviation, pooled over the two groups
  double seeds_needed = 0;     // per case, two-sided alpha test at `power`; inf when diff = 0
  Verdict verdict = Verdict::kUnresolved;
  double bound = 0;   // kNoEffect: the largest |relative change| the interval allows
  int resamples = 0;  // resamples with a finite value
  int min_seeds = 0;  // BootstrapOptions::min_seeds it was judged by
  bool ok = false;    // both groups have a value
};
Effect compare_groups(const SeedGroup& ref, const SeedGroup& other, const BootstrapOptions& o = {});

// The standard normal quantile (inverse CDF) of p in (0, 1).
double normal_quantile(double p);
// Seeds per group a two-sided test at alpha needs to detect delta with the given power
// when one seed's standard deviation is sigma (normal approximation, rounded up, at least
// 2 so that the spread can be estimated): 2 (z_{1-alpha/2} + z_power)^2 sigma^2 / delta^2.
// Infinity when delta is 0.
double seeds_for_power(double sigma, double delta, double alpha = 0.05, double power = 0.8);
// The two-sided 95 % quantile of Student's t with df degrees of freedom (df >= 1).
double student_t_975(int df);

// "grows", "falls", "no effect larger than 4.2 %", "unresolved", "unresolved (one seed)",
// "unresolved (2 seeds a case, a verdict needs 3)".
std::string verdict_text(const Effect& e);

}  // namespace rockcut
