// rockcut: automatic calibration by secant / fixed-point iterations on lab runs.
#include "drivers/calibrate.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "io/atomic_file.hpp"

namespace rockcut {

CalibrationOptions calibration_defaults() {
  CalibrationOptions o;
  o.ucs_spec.shape = SpecimenShape::kRectangle;
  o.ucs_spec.width = 0.025;
  o.ucs_spec.height = 0.05;
  o.brazilian_spec = o.ucs_spec;
  o.brazilian_spec.shape = SpecimenShape::kCircle;
  o.brazilian_spec.diameter = 0.04;
  o.ucs_spec.kn = o.brazilian_spec.kn = kGenerationKn;
  o.threads = std::max(1, omp_get_max_threads());
  return o;
}

namespace {

// A specimen for a seed, through a cache file in dir if dir is given.
Specimen get_specimen(const SpecimenSpec& spec, uint64_t seed, const std::string& dir,
                      const char* tag) {
  if (dir.empty()) return make_specimen(spec, seed);
  char name[64];
  std::snprintf(name, sizeof name, "/%s-seed%llu.txt", tag, (unsigned long long)seed);
  return specimen_from_cache(dir + name, spec, seed);
}

Material make_material(const CalibrationOptions& o, double kn, double ratio, double tn,
                       double beta) {
  const double cov = o.std_over_mean;
  Material m;
  m.name = o.name;
  m.density = o.density;
  m.kn = kn;
  m.ks = kn / ratio;
  m.mu = o.friction;
  if (o.bond == BondModel::kParallel) {
    // tn stays a force, spread over the bond section 2 lambda R t of a mean disc; the
    // bond's stiffness per area is the contact's spread the same way, with the same
    // kn/ks. Strengths and E then stay linear in tn and kn, as for the contact bond.
    const double area = 2.0 * o.pb_lambda * 0.5 * (o.ucs_spec.rmin + o.ucs_spec.rmax) * 1.0;
    m.bond = BondModel::kParallel;
    m.pb_lambda = o.pb_lambda;
    m.pb_kn = kn / area;
    m.pb_ks = m.pb_kn / ratio;
    m.pb_tn_mean = tn / area;
    m.pb_tn_std = cov * tn / area;
    m.pb_ts_mean = beta * tn / area;
    m.pb_ts_std = cov * beta * tn / area;
    return m;
  }
  m.bond = BondModel::kContact;
  m.tn_mean = tn;
  m.tn_std = cov * tn;
  m.ts_mean = beta * tn;
  m.ts_std = cov * beta * tn;
  return m;
}

// Mean normal and shear strengths and the normal deviation of either bond model, in
// its own units (N for the contact bond, Pa for the parallel bond).
struct Strengths {
  double tn, ts, tn_std;
  const char* unit;
};
Strengths strengths_of(const Material& m) {
  if (m.bond == BondModel::kParallel) return {m.pb_tn_mean, m.pb_ts_mean, m.pb_tn_std, "Pa"};
  return {m.tn_mean, m.ts_mean, m.tn_std, "N"};
}

// Next x from a secant on (x, y) pairs aiming at y_target; the first step uses slope0.
double secant(const std::vector<double>& x, const std::vector<double>& y, double y_target,
              double slope0) {
  const size_t n = x.size();
  double slope = slope0;
  if (n >= 2 && std::fabs(x[n - 1] - x[n - 2]) > 1e-12) {
    const double s = (y[n - 1] - y[n - 2]) / (x[n - 1] - x[n - 2]);
    if (s * slope0 > 0.0) slope = s;  // keep the known sign of the dependence
  }
  return x[n - 1] + (y_target - y[n - 1]) / slope;
}

struct Ctx {
  const CalibrationTarget& t;
  const CalibrationOptions& o;
  CalibrationResult& r;
  std::vector<Specimen> ucs, braz;
};

void note(Ctx& c, const std::string& line) {
  c.r.log.push_back(line);
  if (c.o.verbose) std::fprintf(stderr, "calibrate %s: %s\n", c.o.name.c_str(), line.c_str());
}

// Stage 1: kn/ks from nu, kn from E, on elastic runs of the first seed.
void elastic_stage(Ctx& c, double& kn, double& ratio, double& dnu_dratio) {
  LabOptions lo = c.o.lab;
  lo.unbreakable = true;
  lo.stop_stress = 0.5 * c.t.ucs;
  std::vector<double> xs, ys;
  for (int k = 0; k < c.o.max_elastic_runs; ++k) {
    const Material m = make_material(c.o, kn, ratio, 1.0, 1.0);
    const UcsResult u = run_ucs(c.ucs[0], m, lo, c.o.seeds[0]);
    ++c.r.lab_runs;
    char buf[200];
    std::snprintf(buf, sizeof buf, "elastic: kn %.4g N/m kn/ks %.3f -> E %.3f GPa nu %.4f (%.1f s)",
                  kn, ratio, u.E * 1e-9, u.nu, u.run.seconds);
    note(c, buf);
    xs.push_back(ratio);
    ys.push_back(u.nu);
    c.r.elastic_E = u.E;
    kn *= c.t.E / u.E;
    const bool ok_nu = std::fabs(u.nu - c.t.nu) < c.o.tol_nu;
    if (ok_nu && std::fabs(u.E / c.t.E - 1.0) < c.o.tol_E) break;
    if (!ok_nu)
      ratio = std::clamp(secant(xs, ys, c.t.nu, 0.08), c.o.kn_over_ks_min, c.o.kn_over_ks_max);
  }
  dnu_dratio = 0.08;
  if (xs.size() >= 2 && std::fabs(xs.back() - xs.front()) > 1e-6) {
    const double s = (ys.back() - ys.front()) / (xs.back() - xs.front());
    if (s > 0.0 && std::isfinite(s)) dnu_dratio = s;
  }
}

struct Macro {
  double ucs, tensile, E, nu;
};

// UCS and Brazilian runs of every seed, the seeds spread over the threads (each run
// is far below the engine's parallel thresholds, so this is where 2 cores pay off).
// Results and log lines keep the seed order: the same on 1 and 2 threads.
std::vector<Macro> run_seeds(Ctx& c, const Material& m) {
  const int n = int(c.o.seeds.size());
  std::vector<UcsResult> u(n);
  std::vector<BrazilianResult> b(n);
  std::vector<std::string> err(2 * n);  // one slot per task: no two threads write one
#pragma omp parallel for schedule(dynamic, 1) num_threads(std::max(1, std::min(c.o.threads, 2 * n)))
  for (int k = 0; k < 2 * n; ++k) {
    const int i = k / 2;
    try {
      if (k % 2 == 0)
        u[i] = run_ucs(c.ucs[i], m, c.o.lab, c.o.seeds[i]);
      else
        b[i] = run_brazilian(c.braz[i], m, c.o.lab, c.o.seeds[i]);
    } catch (const std::exception& e) {
      err[k] = e.what();
    }
  }
  std::vector<Macro> out;
  for (int i = 0; i < n; ++i) {
    for (int k = 2 * i; k < 2 * i + 2; ++k)
      if (!err[k].empty()) throw std::runtime_error("calibrate: " + err[k]);
    c.r.lab_runs += 2;
    char buf[300];
    const Strengths sg = strengths_of(m);
    std::snprintf(
        buf, sizeof buf,
        "seed %llu: kn %.4g kn/ks %.3f mu %.2f tn %.4g %s ts/tn %.3f cov %.3f -> UCS %.2f MPa "
        "sigma_t %.3f MPa E %.3f GPa nu %.4f (cracks %d+%d, %d+%d; %.1f + %.1f s)",
        (unsigned long long)c.o.seeds[i], m.kn, m.kn / m.ks, m.mu, sg.tn, sg.unit, sg.ts / sg.tn,
        sg.tn_std / sg.tn, u[i].ucs * 1e-6, b[i].sigma_t * 1e-6, u[i].E * 1e-9, u[i].nu,
        u[i].tensile, u[i].shear, b[i].tensile, b[i].shear, u[i].run.seconds, b[i].run.seconds);
    note(c, buf);
    out.push_back({u[i].ucs, b[i].sigma_t, u[i].E, u[i].nu});
  }
  return out;
}

Stat stat_of(const std::vector<double>& v) {
  Stat s;
  double lo = 1e300, hi = -1e300;
  for (double x : v) s.mean += x / double(v.size()), lo = std::min(lo, x), hi = std::max(hi, x);
  s.spread = hi - lo;
  return s;
}

struct Iteration {
  Material m;
  Stat ucs, tensile, E, nu;
  double score = 1e300;
  int index = 0;
};

// Rank of an iteration, lower is better: errors relative to their done-when
// tolerances, so below 1 means met. Met iterations first (by their worst error), then
// those that meet UCS, E and nu (by the tensile error: the strength ratio may be out of
// the model's reach, and the stiffness and compressive strength matter most to a cut),
// then the rest by their worst error.
double score_of(const CalibrationTarget& t, const Iteration& x) {
  const double primary =
      std::max({std::fabs(x.ucs.mean / t.ucs - 1) / 0.05, std::fabs(x.E.mean / t.E - 1) / 0.05,
                std::fabs(x.nu.mean - t.nu) / 0.03});
  const double st = std::fabs(x.tensile.mean / t.tensile - 1) / 0.10;
  if (primary <= 1.0 && st <= 1.0) return std::max(primary, st);
  if (primary <= 1.0) return 1e3 + st;
  return 1e6 + std::max(primary, st);
}

// Next log(ts/tn): false position across the tightest bracket once the target ratio
// is bracketed (the largest ts/tn still below the target ratio, the smallest above it:
// the ratio grows with ts/tn), else the secant on the last two. The ratio is a noisy
// function of ts/tn (+-10 % per 3-seed mean), so a plain secant wandered off (rock 5:
// 0.5 -> 0.87 -> 3.1), and a bracket of the closest ratios stuck at one end.
double next_log_beta(const std::vector<double>& lb, const std::vector<double>& lr, double want) {
  int lo = -1, hi = -1;
  for (int i = 0; i < int(lr.size()); ++i)
    if (lr[i] <= want && (lo < 0 || lb[i] > lb[lo])) lo = i;
  for (int i = 0; i < int(lr.size()); ++i)
    if (lr[i] > want && (lo < 0 || lb[i] > lb[lo]) && (hi < 0 || lb[i] < lb[hi])) hi = i;
  if (lo >= 0 && hi >= 0 && lr[hi] > lr[lo])
    return lb[lo] + (want - lr[lo]) * (lb[hi] - lb[lo]) / (lr[hi] - lr[lo]);
  return secant(lb, lr, want, 0.5);
}

// Stage 2 on every seed each iteration (one small specimen scatters by ~10 %, and the
// mean is what the done-when criteria judge). Returns the best iteration, not the last.
Iteration strength_stage(Ctx& c, double kn, double ratio, double dnu) {
  const CalibrationTarget& t = c.t;
  const CalibrationOptions& o = c.o;
  double tn = t.tensile * 5e-3 *
              (0.5 * (o.ucs_spec.rmin + o.ucs_spec.rmax) / 0.5e-3);  // sigma_t ~ 0.2 tn / (1 mm)
  double beta = 2.0;
  std::vector<double> lb, lr;
  const double want = std::log(t.ucs / t.tensile);
  Iteration best;
  for (int it = 0; it < o.max_strength_iterations; ++it) {
    ++c.r.iterations;
    Iteration x;
    x.index = it + 1;
    x.m = make_material(o, kn, ratio, tn, beta);
    std::vector<double> u, s, e, n;
    for (const Macro& mm : run_seeds(c, x.m))
      u.push_back(mm.ucs), s.push_back(mm.tensile), e.push_back(mm.E), n.push_back(mm.nu);
    x.ucs = stat_of(u), x.tensile = stat_of(s), x.E = stat_of(e), x.nu = stat_of(n);
    x.score = score_of(t, x);
    if (x.score < best.score) best = x;
    const Macro mm{x.ucs.mean, x.tensile.mean, x.E.mean, x.nu.mean};
    const bool done = std::fabs(mm.ucs / t.ucs - 1) < o.tol_ucs &&
                      std::fabs(mm.tensile / t.tensile - 1) < o.tol_tensile &&
                      std::fabs(mm.E / t.E - 1) < o.tol_E && std::fabs(mm.nu - t.nu) < o.tol_nu;
    if (done || it + 1 == o.max_strength_iterations) break;
    // Stiffness corrections from the full test (strengths barely depend on kn);
    // nu by the elastic stage's slope, damped (the full-test nu is noisier).
    kn *= t.E / mm.E;
    if (mm.nu > 0.0 && mm.nu < 0.5)
      ratio = std::clamp(ratio + 0.7 * (t.nu - mm.nu) / dnu, o.kn_over_ks_min, o.kn_over_ks_max);
    // ts/tn from the strength ratio; tn from sigma_t (mostly set by tn), or from UCS
    // once ts/tn is at its bound and the ratio out of reach.
    lb.push_back(std::log(beta));
    lr.push_back(std::log(mm.ucs / mm.tensile));
    const double nb = std::exp(next_log_beta(lb, lr, want));
    const double beta_new = std::clamp(nb, o.ratio_min, o.ratio_max);
    const bool capped = beta_new != nb && std::fabs(beta_new - beta) < 1e-12;
    tn *= capped ? t.ucs / mm.ucs : t.tensile / mm.tensile;
    beta = beta_new;
  }
  return best;
}

}  // namespace

CalibrationResult calibrate(const CalibrationTarget& t, const CalibrationOptions& o) {
  if (!(t.ucs > 0 && t.tensile > 0 && t.E > 0 && t.nu > 0 && t.nu < 0.5))
    throw std::runtime_error("calibrate: target needs positive UCS, tensile, E and 0 < nu < 0.5");
  if (o.seeds.empty()) throw std::runtime_error("calibrate: no seeds");
  for (const SpecimenSpec* sp : {&o.ucs_spec, &o.brazilian_spec}) {
    const std::string big = specimen_size_problem(*sp, o.max_discs);
    if (!big.empty())
      throw std::runtime_error("calibrate: " + big +
                               "; give larger radii (--rmin-mm, --rmax-mm) or raise the limit "
                               "(--max-discs N) if the machine can hold it");
  }
  const double t0 = omp_get_wtime();
  CalibrationResult r;
  Ctx c{t, o, r, {}, {}};
  const int ns = int(o.seeds.size());
  c.ucs.resize(ns), c.braz.resize(ns);
  std::vector<std::string> err(2 * ns);
  // Specimens are independent and seeded: generated side by side, the same bits.
#pragma omp parallel for schedule(dynamic, 1) num_threads(std::max(1, std::min(o.threads, 2 * ns)))
  for (int k = 0; k < 2 * ns; ++k) {
    try {
      if (k % 2 == 0)
        c.ucs[k / 2] = get_specimen(o.ucs_spec, o.seeds[k / 2], o.specimen_dir, "ucs");
      else
        c.braz[k / 2] = get_specimen(o.brazilian_spec, o.seeds[k / 2], o.specimen_dir, "brazilian");
    } catch (const std::exception& e) {
      err[k] = e.what();
    }
  }
  for (const std::string& e : err)
    if (!e.empty()) throw std::runtime_error("calibrate: " + e);
  for (int i = 0; i < ns; ++i) {
    const std::string sd = std::to_string(o.seeds[i]);
    r.specimens.push_back("UCS seed " + sd + ": " + specimen_report(c.ucs[i]));
    r.specimens.push_back("Brazilian seed " + sd + ": " + specimen_report(c.braz[i]));
  }
  // Starting point: E ~ 0.3 kn / t on these packings.
  double kn = t.E / 0.3, ratio = 1.5, dnu = 0.08;  // dnu: d nu / d(kn/ks)
  elastic_stage(c, kn, ratio, dnu);
  const Iteration best = strength_stage(c, kn, ratio, dnu);
  r.material = best.m;
  r.best_iteration = best.index;
  r.ucs = best.ucs, r.tensile = best.tensile, r.E = best.E, r.nu = best.nu;
  r.spec = o.ucs_spec;
  r.spec.diameter = o.brazilian_spec.diameter;
  r.met = std::fabs(r.E.mean / t.E - 1) <= 0.05 && std::fabs(r.ucs.mean / t.ucs - 1) <= 0.05 &&
          std::fabs(r.nu.mean - t.nu) <= 0.03 && std::fabs(r.tensile.mean / t.tensile - 1) <= 0.10;
  r.seconds = omp_get_wtime() - t0;
  return r;
}

CalibrationRecord calibration_record(const CalibrationResult& r, const CalibrationTarget& t,
                                     const CalibrationOptions& o) {
  CalibrationRecord c;
  c.present = true;
  c.target_ucs_MPa = t.ucs * 1e-6, c.target_tensile_MPa = t.tensile * 1e-6;
  c.target_E_GPa = t.E * 1e-9, c.target_poisson = t.nu;
  c.ucs_MPa = r.ucs.mean * 1e-6, c.ucs_spread_MPa = r.ucs.spread * 1e-6;
  c.tensile_MPa = r.tensile.mean * 1e-6, c.tensile_spread_MPa = r.tensile.spread * 1e-6;
  c.E_GPa = r.E.mean * 1e-9, c.E_spread_GPa = r.E.spread * 1e-9;
  c.poisson = r.nu.mean, c.poisson_spread = r.nu.spread;
  c.seeds = int(o.seeds.size());
  c.iterations = r.iterations;
  c.seconds = r.seconds;
  c.platen_speed_m_per_s = o.lab.platen_speed;
  return c;
}

void write_calibration_report(const CalibrationResult& r, const CalibrationTarget& t,
                              const CalibrationOptions& o, const std::string& path) {
  std::ostringstream f;
  char b[400];
  f << "# Calibration of " << o.name << "\n\n";
  f << "Produced by `calibrate()` (drivers/calibrate.cpp); seeds";
  for (uint64_t s : o.seeds) f << " " << s;
  f << ". Mean ± spread (max − min) over the seeds.\n\n";
  f << "| property | target | achieved | error |\n|---|---|---|---|\n";
  auto row = [&](const char* name, double tv, const Stat& s, double scale, const char* unit,
                 bool abs) {
    const double err = abs ? s.mean - tv : 100.0 * (s.mean / tv - 1.0);
    std::snprintf(b, sizeof b, "| %s | %.4g %s | %.4g ± %.2g %s | %+.3g%s |\n", name, tv * scale,
                  unit, s.mean * scale, s.spread * scale, unit, err * (abs ? 1 : 1),
                  abs ? "" : " %");
    f << b;
  };
  row("UCS", t.ucs, r.ucs, 1e-6, "MPa", false);
  row("tensile (Brazilian)", t.tensile, r.tensile, 1e-6, "MPa", false);
  row("E", t.E, r.E, 1e-9, "GPa", false);
  row("Poisson's ratio", t.nu, r.nu, 1.0, "", true);
  std::snprintf(b, sizeof b, "\nUCS / sigma_t: target %.2f, achieved %.2f.\n", t.ucs / t.tensile,
                r.ucs.mean / r.tensile.mean);
  f << b;
  f << (r.met ? "\nAll done-when tolerances met (E, UCS within 5 %, nu within 0.03, sigma_t within "
                "10 %).\n"
              : "\n**Not all done-when tolerances met** (E, UCS within 5 %, nu within 0.03, "
                "sigma_t within 10 %); see the log.\n");
  const Material& m = r.material;
  const Strengths sg = strengths_of(m);
  const bool pb = m.bond == BondModel::kParallel;
  std::snprintf(b, sizeof b,
                "\n## Micro parameters\n\nkn = %.4g N/m, kn/ks = %.4g, friction = %.2f, %s bond "
                "tn = %.4g ± %.3g %s, ts = %.4g %s (ts/tn = %.3f, deviation / mean = %.3f), "
                "density %.0f kg/m³.\n",
                m.kn, m.kn / m.ks, m.mu, pb ? "parallel" : "contact", sg.tn, sg.tn_std, sg.unit,
                sg.ts, sg.unit, sg.ts / sg.tn, sg.tn_std / sg.tn, m.density);
  f << b;
  if (pb) {
    std::snprintf(b, sizeof b, "Parallel bond: lambda = %.3g, kn = %.4g Pa/m, ks = %.4g Pa/m.\n",
                  m.pb_lambda, m.pb_kn, m.pb_ks);
    f << b;
  }
  std::snprintf(b, sizeof b,
                "\n## Cost\n\n%d lab runs (%d strength iterations; iteration %d kept), %.1f s wall "
                "on %d thread(s), "
                "the seeds side by side (platen speed %.3g m/s each).\n\n## Specimens\n\n",
                r.lab_runs, r.iterations, r.best_iteration, r.seconds, o.threads,
                o.lab.platen_speed);
  f << b;
  for (const auto& s : r.specimens) f << "- " << s << "\n";
  f << "\n## Run log\n\n```\n";
  for (const auto& l : r.log) f << l << "\n";
  f << "```\n";
  write_file_atomic(path, f.str());
}

}  // namespace rockcut
