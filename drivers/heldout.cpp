// rockcut: a calibrated material on held-out seeds (see heldout.hpp).
#include "drivers/heldout.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "drivers/labtests.hpp"
#include "setup/specimen.hpp"

namespace rockcut {

namespace {

struct PropDef {
  const char* name;
  const char* unit;
  double scale;
  bool relative;
};

constexpr PropDef kProps[4] = {{"UCS", "MPa", 1e-6, true},
                               {"tensile (Brazilian)", "MPa", 1e-6, true},
                               {"E", "GPa", 1e-9, true},
                               {"Poisson's ratio", "", 1.0, false}};

std::string format_g(double v, int prec) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*g", prec, v);
  return buf;
}

void finish(HeldOutProperty& p) {
  const size_t n = p.values.size();
  p.mean = 0;
  for (double v : p.values) p.mean += v / double(n);
  double ss = 0;
  for (double v : p.values) ss += (v - p.mean) * (v - p.mean);
  p.sd = n > 1 ? std::sqrt(ss / double(n - 1)) : 0.0;
  const double half = n > 1 ? student_t_975(int(n) - 1) * p.sd / std::sqrt(double(n)) : NAN;
  p.ci = {p.mean - half, p.mean + half};
  p.error = p.relative ? p.mean / p.target - 1.0 : p.mean - p.target;
  p.met = std::isfinite(p.error) && std::fabs(p.error) <= p.tolerance;
}

}  // namespace

HeldOutResult held_out_stats(const std::vector<std::vector<double>>& per_seed,
                             const CalibrationTarget& t, const std::vector<uint64_t>& seeds) {
  if (per_seed.empty() || per_seed.size() != seeds.size())
    throw std::runtime_error("held-out check: one row of values per seed is needed");
  const double targets[4] = {t.ucs, t.tensile, t.E, t.nu};
  HeldOutResult r;
  r.seeds = seeds;
  r.met = true;
  for (int q = 0; q < 4; ++q) {
    HeldOutProperty p;
    p.name = kProps[q].name;
    p.unit = kProps[q].unit;
    p.scale = kProps[q].scale;
    p.relative = kProps[q].relative;
    p.target = targets[q];
    p.tolerance = p.relative ? kHeldOutRelTol : kHeldOutNuTol;
    for (const auto& row : per_seed) {
      if (row.size() != 4) throw std::runtime_error("held-out check: a row needs 4 values");
      p.values.push_back(row[q]);
    }
    finish(p);
    r.met = r.met && p.met;
    r.props.push_back(p);
  }
  return r;
}

HeldOutResult held_out_check(const Material& m, const CalibrationTarget& t,
                             const CalibrationOptions& o, const std::vector<uint64_t>& seeds,
                             const std::vector<uint64_t>& fitted) {
  if (seeds.empty()) throw std::runtime_error("held-out check: no seeds");
  for (uint64_t s : seeds)
    if (std::find(fitted.begin(), fitted.end(), s) != fitted.end())
      throw std::runtime_error("held-out check: seed " + std::to_string(s) +
                               " is one the calibration fitted (--seeds); held-out seeds must "
                               "be others");
  const double t0 = omp_get_wtime();
  const int n = int(seeds.size());
  std::vector<UcsResult> u(n);
  std::vector<BrazilianResult> b(n);
  std::vector<std::string> err(2 * n);  // one slot per task
#pragma omp parallel for schedule(dynamic, 1) num_threads(std::max(1, std::min(o.threads, 2 * n)))
  for (int k = 0; k < 2 * n; ++k) {
    const int i = k / 2;
    try {
      if (k % 2 == 0)
        u[i] = run_ucs(make_specimen(o.ucs_spec, seeds[i]), m, o.lab, seeds[i]);
      else
        b[i] = run_brazilian(make_specimen(o.brazilian_spec, seeds[i]), m, o.lab, seeds[i]);
    } catch (const std::exception& e) {
      err[k] = std::string(k % 2 == 0 ? "UCS" : "Brazilian") + " test of seed " +
               std::to_string(seeds[i]) + ": " + e.what();
    }
  }
  for (const std::string& e : err)
    if (!e.empty()) throw std::runtime_error("held-out check: " + e);
  std::vector<std::vector<double>> rows;
  std::vector<std::string> log;
  for (int i = 0; i < n; ++i) {
    rows.push_back({u[i].ucs, b[i].sigma_t, u[i].E, u[i].nu});
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "seed %llu: UCS %.2f MPa sigma_t %.3f MPa E %.3f GPa nu %.4f (%.1f + %.1f s)",
                  (unsigned long long)seeds[i], u[i].ucs * 1e-6, b[i].sigma_t * 1e-6, u[i].E * 1e-9,
                  u[i].nu, u[i].run.seconds, b[i].run.seconds);
    log.push_back(buf);
  }
  HeldOutResult r = held_out_stats(rows, t, seeds);
  r.log = log;
  r.seconds = omp_get_wtime() - t0;
  return r;
}

std::string held_out_markdown(const HeldOutResult& r, const std::string& material,
                              const std::vector<uint64_t>& fitted) {
  auto seed_list = [](const std::vector<uint64_t>& v) {
    std::string s;
    for (uint64_t x : v) s += (s.empty() ? "" : " ") + std::to_string(x);
    return s.empty() ? std::string("none recorded") : s;
  };
  std::string md = "# " + material + " on held-out seeds\n\nA UCS and a Brazilian test on " +
                   std::to_string(r.seeds.size()) + " specimen seeds (" + seed_list(r.seeds) +
                   ") that the calibration did not fit (it fitted: " + seed_list(fitted) +
                   "). Mean over the seeds with its 95 % t interval; the tolerance is on the "
                   "mean: UCS, sigma_t and E within 5 % of the target, nu within 0.02.\n\n"
                   "| property | target | held-out mean | 95 % interval | sd | error | "
                   "tolerance | verdict |\n|---|---|---|---|---|---|---|---|\n";
  for (const auto& p : r.props) {
    auto v = [&p](double x) {
      return format_g(x * p.scale, 4) + (p.unit.empty() ? "" : " ") + p.unit;
    };
    const std::string err = p.relative ? format_g(100 * p.error, 3) + " %" : format_g(p.error, 3);
    const std::string tol = p.relative ? "5 %" : "0.02";
    md += "| " + p.name + " | " + v(p.target) + " | " + v(p.mean) + " | [" + v(p.ci.lo) + ", " +
          v(p.ci.hi) + "] | " + v(p.sd) + " | " + err + " | " + tol + " | " +
          (p.met ? "meets" : "**misses**") + " |\n";
  }
  md += std::string("\n") +
        (r.met ? "Every property meets its tolerance on the held-out seeds.\n"
               : "**Not every property meets its tolerance on the held-out seeds.**\n");
  if (r.seeds.size() < 3) md += "\nFewer than 3 seeds: the intervals mean little.\n";
  md += "\n## Runs (" + format_g(r.seconds, 3) + " s)\n\n```\n";
  for (const auto& l : r.log) md += l + "\n";
  return md + "```\n";
}

}  // namespace rockcut
