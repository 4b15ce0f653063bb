// rockcut: bootstrap intervals, seed counts and verdicts over ensembles of seeds.
#include "analysis/ensemble_stats.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

namespace rockcut {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// The statistic of the seeds idx[0..n) of s (a resample when idx repeats seeds).
double statistic_of(const SeedSample& s, const std::vector<size_t>& idx) {
  if (idx.empty()) return kNaN;
  double sum_num = 0, sum_den = 0;
  for (size_t k : idx) {
    sum_num += s.num[k];
    if (s.pooled()) sum_den += s.den[k];
  }
  if (!s.pooled()) return sum_num / double(idx.size());
  return sum_den > 0 ? sum_num / sum_den : kNaN;
}

std::vector<size_t> all_seeds(const SeedSample& s) {
  std::vector<size_t> idx(s.pooled() ? std::min(s.num.size(), s.den.size()) : s.num.size());
  for (size_t k = 0; k < idx.size(); ++k) idx[k] = k;
  return idx;
}

// One bootstrap replicate of the group's statistic: every case redraws its own seeds.
double resampled(const SeedGroup& g, std::mt19937_64& rng, std::vector<size_t>& idx) {
  if (g.empty()) return kNaN;
  double sum = 0;
  for (const SeedSample& s : g) {
    const size_t n = all_seeds(s).size();
    if (n == 0) return kNaN;
    std::uniform_int_distribution<size_t> pick(0, n - 1);
    idx.resize(n);
    for (size_t& k : idx) k = pick(rng);
    sum += statistic_of(s, idx);
  }
  return sum / double(g.size());
}

int fewest_seeds(const SeedGroup& g) {
  if (g.empty()) return 0;
  size_t n = all_seeds(g.front()).size();
  for (const SeedSample& s : g) n = std::min(n, all_seeds(s).size());
  return int(n);
}

// One seed's spread about the group statistic, a mean over m cases: sqrt(sum sd_c^2) / m,
// so that with n seeds a case the group statistic's standard error is this / sqrt(n).
double group_sd(const SeedGroup& g) {
  double var = 0;
  for (const SeedSample& s : g) var += sample_sd(s) * sample_sd(s);
  return g.empty() ? kNaN : std::sqrt(var) / double(g.size());
}

Verdict decide(const Effect& e, double tight) {
  const int fewest = std::max(2, e.min_seeds);
  if (!e.ok || e.n_ref < fewest || e.n_other < fewest || e.resamples == 0)
    return Verdict::kUnresolved;
  if (e.diff_ci.lo > 0) return Verdict::kGrows;
  if (e.diff_ci.hi < 0) return Verdict::kFalls;
  if (e.ref != 0 && e.diff_ci.half_width() < tight * std::abs(e.ref)) return Verdict::kNoEffect;
  return Verdict::kUnresolved;
}

}  // namespace

double sample_statistic(const SeedSample& s) { return statistic_of(s, all_seeds(s)); }

double group_statistic(const SeedGroup& g) {
  if (g.empty()) return kNaN;
  double sum = 0;
  for (const SeedSample& s : g) sum += sample_statistic(s);
  return sum / double(g.size());
}

double sample_sd(const SeedSample& s) {
  const std::vector<size_t> idx = all_seeds(s);
  const double r = statistic_of(s, idx);
  if (idx.size() < 2 || !std::isfinite(r)) return 0;
  double ss = 0, sum_den = 0;
  for (size_t k : idx) {
    const double dev = s.pooled() ? s.num[k] - r * s.den[k] : s.num[k] - r;
    ss += dev * dev;
    if (s.pooled()) sum_den += s.den[k];
  }
  const double sd = std::sqrt(ss / double(idx.size() - 1));
  return s.pooled() ? sd / (sum_den / double(idx.size())) : sd;
}

std::vector<double> bootstrap_statistics(const SeedGroup& g, const BootstrapOptions& o) {
  std::mt19937_64 rng(o.seed);
  std::vector<size_t> idx;
  std::vector<double> out;
  out.reserve(size_t(std::max(o.resamples, 0)));
  for (int b = 0; b < o.resamples; ++b) {
    const double v = resampled(g, rng, idx);
    if (std::isfinite(v)) out.push_back(v);
  }
  return out;
}

Interval percentile_interval(std::vector<double> v, double level) {
  if (v.empty()) return {kNaN, kNaN};
  std::sort(v.begin(), v.end());
  auto quantile = [&v](double q) {
    const double pos = q * double(v.size() - 1);
    const size_t k = size_t(std::floor(pos));
    if (k + 1 >= v.size()) return v.back();
    return v[k] + (pos - double(k)) * (v[k + 1] - v[k]);
  };
  return {quantile(0.5 * (1 - level)), quantile(0.5 * (1 + level))};
}

Effect compare_groups(const SeedGroup& ref, const SeedGroup& other, const BootstrapOptions& o) {
  Effect e;
  e.ref = group_statistic(ref);
  e.other = group_statistic(other);
  e.ok = std::isfinite(e.ref) && std::isfinite(e.other);
  e.diff = e.other - e.ref;
  e.rel = e.ref != 0 ? e.diff / e.ref : kNaN;
  e.n_ref = fewest_seeds(ref);
  e.n_other = fewest_seeds(other);
  e.min_seeds = o.min_seeds;
  const int dof = e.n_ref + e.n_other - 2;
  const double s_ref = group_sd(ref), s_other = group_sd(other);
  e.sigma_pooled =
      dof > 0 ? std::sqrt(((e.n_ref - 1) * s_ref * s_ref + (e.n_other - 1) * s_other * s_other) /
                          double(dof))
              : kNaN;
  e.seeds_needed = std::isfinite(e.sigma_pooled) && e.ok
                       ? seeds_for_power(e.sigma_pooled, e.diff, o.alpha, o.power)
                       : kNaN;
  if (!e.ok) return e;
  // One generator for both groups, so that the pair of replicates is one draw.
  std::mt19937_64 rng(o.seed);
  std::vector<size_t> idx;
  std::vector<double> diffs, rels;
  for (int b = 0; b < o.resamples; ++b) {
    const double r = resampled(ref, rng, idx), x = resampled(other, rng, idx);
    if (!std::isfinite(r) || !std::isfinite(x)) continue;
    diffs.push_back(x - r);
    if (r != 0) rels.push_back((x - r) / r);
  }
  e.resamples = int(diffs.size());
  e.diff_ci = percentile_interval(diffs, o.level);
  e.rel_ci = percentile_interval(rels, o.level);
  e.verdict = decide(e, o.tight);
  if (e.verdict == Verdict::kNoEffect)
    e.bound = std::max(std::abs(e.diff_ci.lo), std::abs(e.diff_ci.hi)) / std::abs(e.ref);
  return e;
}

// Acklam's rational approximation (relative error 1.2e-9), then one Halley step on erfc.
double normal_quantile(double p) {
  if (!(p > 0 && p < 1)) return p == 0 ? -kInf : p == 1 ? kInf : kNaN;
  static const double a[] = {-3.969683028665376e+01, 2.209460984245205e+02,  -2.759285104469687e+02,
                             1.383577518672690e+02,  -3.066479806614716e+01, 2.506628277459239e+00};
  static const double b[] = {-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02,
                             6.680131188771972e+01, -1.328068155288572e+01};
  static const double c[] = {-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                             -2.549732539343734e+00, 4.374664141464968e+00,  2.938163982698783e+00};
  static const double d[] = {7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00,
                             3.754408661907416e+00};
  const double lo = 0.02425;
  double x;
  if (p < lo || p > 1 - lo) {
    const double q = std::sqrt(-2 * std::log(p < lo ? p : 1 - p));
    x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1);
    if (p > 1 - lo) x = -x;
  } else {
    const double q = p - 0.5, r = q * q;
    x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
        (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1);
  }
  const double err = 0.5 * std::erfc(-x / std::sqrt(2.0)) - p;
  const double u = err * std::sqrt(2 * M_PI) * std::exp(0.5 * x * x);
  return x - u / (1 + 0.5 * x * u);
}

double seeds_for_power(double sigma, double delta, double alpha, double power) {
  if (delta == 0) return kInf;
  const double z = normal_quantile(1 - 0.5 * alpha) + normal_quantile(power);
  const double n = 2 * z * z * sigma * sigma / (delta * delta);
  return std::max(2.0, std::ceil(n));
}

double student_t_975(int df) {
  static const double table[] = {12.706205, 4.302653, 3.182446, 2.776445, 2.570582, 2.446912,
                                 2.364624,  2.306004, 2.262157, 2.228139, 2.200985, 2.178813,
                                 2.160369,  2.144787, 2.131450, 2.119905, 2.109816, 2.100922,
                                 2.093024,  2.085963, 2.079614, 2.073873, 2.068658, 2.063899,
                                 2.059539,  2.055529, 2.051831, 2.048407, 2.045230, 2.042272};
  if (df < 1) return kNaN;
  if (df <= 30) return table[df - 1];
  // Cornish-Fisher expansion about the normal quantile: below 1e-6 off from df = 30 on.
  const double z = normal_quantile(0.975), v = df, z2 = z * z;
  const double g1 = (z2 + 1) * z / 4, g2 = ((5 * z2 + 16) * z2 + 3) * z / 96;
  const double g3 = (((3 * z2 + 19) * z2 + 17) * z2 - 15) * z / 384;
  return z + g1 / v + g2 / (v * v) + g3 / (v * v * v);
}

std::string verdict_text(const Effect& e) {
  char b[64];
  switch (e.verdict) {
    case Verdict::kGrows:
      return "grows";
    case Verdict::kFalls:
      return "falls";
    case Verdict::kNoEffect:
      std::snprintf(b, sizeof b, "no effect larger than %.2g %%", 100 * e.bound);
      return b;
    case Verdict::kUnresolved:
      break;
  }
  if (!e.ok) return "unresolved (no value)";
  const int n = std::min(e.n_ref, e.n_other);
  if (n < 2) return "unresolved (one seed)";
  if (n < e.min_seeds)
    return "unresolved (" + std::to_string(n) + " seeds a case, a verdict needs " +
           std::to_string(e.min_seeds) + ")";
  return "unresolved";
}

}  // namespace rockcut
