// rockcut: PFC-style specimen generation, and the specimen file.
#include "setup/specimen.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <random>
#include <sstream>
#include <stdexcept>

#include "engine/engine.hpp"
#include "engine/neighbor.hpp"
#include "io/atomic_file.hpp"
#include "kernels/wall_geometry.hpp"

namespace rockcut {

double uniform01(uint64_t bits) { return double(bits >> 11) * 0x1.0p-53; }

namespace {

double box_area(const SpecimenSpec& s) {
  return s.shape == SpecimenShape::kRectangle ? s.width * s.height
                                              : 0.25 * M_PI * s.diameter * s.diameter;
}

void set_radius(ParticleState& p, size_t k, double r, double rho, double t) {
  p.r[k] = r;
  p.m[k] = rho * M_PI * r * r * t;
  p.inertia[k] = 0.5 * p.m[k] * r * r;
  p.inv_m[k] = 1.0 / p.m[k];
  p.inv_i[k] = 1.0 / p.inertia[k];
}

// The generation model: frictionless discs of the generation stiffness in a rigid box.
void box_walls(Model& m, const SpecimenSpec& s) {
  Wall w;
  w.kn = s.kn;
  w.ks = s.kn;
  w.mu = 0.0;
  w.group = m.walls.group("box");
  if (s.shape == SpecimenShape::kCircle) {
    w.shape = WallShape::kArc;
    w.cx = s.x0;
    w.cy = s.y0;
    w.rho = 0.5 * s.diameter;
    w.a0 = 0.0;
    w.a1 = 2.0 * M_PI;
    m.walls.walls.push_back(w);
    return;
  }
  const double xa = s.x0, xb = s.x0 + s.width, ya = s.y0, yb = s.y0 + s.height;
  const double pts[5][2] = {{xa, ya}, {xb, ya}, {xb, yb}, {xa, yb}, {xa, ya}};
  for (int e = 0; e < 4; ++e) {
    w.ax = pts[e][0];
    w.ay = pts[e][1];
    w.bx = pts[e + 1][0];
    w.by = pts[e + 1][1];
    m.walls.walls.push_back(w);
  }
}

// Radii drawn until their area fills (1 - porosity) of the box; centres placed at
// random (no overlap check) where the reduced disc lies inside the box.
void place_discs(Model& m, const SpecimenSpec& s, std::mt19937_64& rng, double shrink) {
  const double solid = (1.0 - s.porosity) * box_area(s);
  std::vector<double> radii;
  double area = 0.0;
  while (area < solid) {
    const double r = s.rmin + (s.rmax - s.rmin) * uniform01(rng());
    radii.push_back(r);
    area += M_PI * r * r;
  }
  for (double r : radii) {
    const double rr = r * shrink;
    double x, y;
    if (s.shape == SpecimenShape::kRectangle) {
      x = s.x0 + rr + (s.width - 2 * rr) * uniform01(rng());
      y = s.y0 + rr + (s.height - 2 * rr) * uniform01(rng());
    } else {
      const double big = 0.5 * s.diameter - rr;
      do {
        x = big * (2.0 * uniform01(rng()) - 1.0);
        y = big * (2.0 * uniform01(rng()) - 1.0);
      } while (x * x + y * y > big * big);
      x += s.x0;
      y += s.y0;
    }
    m.p.add(x, y, rr, s.density, m.params.sim.thickness, 0);
  }
}

// Mean unbalanced force / mean contact normal force (PFC's equilibrium measure).
double ubf_ratio(const Model& m) {
  double fsum = 0.0, csum = 0.0;
  size_t nc = 0;
  for (size_t k = 0; k < m.p.size(); ++k) fsum += std::hypot(m.p.fx[k], m.p.fy[k]);
  for (size_t k = 0; k < m.contacts.size(); ++k)
    if (m.contacts.active(k)) {
      csum += std::fabs(m.contacts.fn[k]);
      ++nc;
    }
  if (nc == 0 || csum <= 0.0) return 1.0;
  return (fsum / double(m.p.size())) / (csum / double(nc));
}

// Isotropic stress from the disc-disc contacts: (1 / 2A t) sum f . l, compression +.
double isotropic_stress(const Model& m, double area) {
  double s = 0.0;
  const ContactList& c = m.contacts;
  for (size_t k = 0; k < c.size(); ++k) {
    if (!c.active(k)) continue;
    const double lx = m.p.x[c.j[k]] - m.p.x[c.i[k]], ly = m.p.y[c.j[k]] - m.p.y[c.i[k]];
    s += c.fx[k] * lx + c.fy[k] * ly;
  }
  return s / (2.0 * area * m.params.sim.thickness);
}

// Where the last cycling stopped: its unbalanced force ratio, and whether at the cap.
struct CyclingEnd {
  double ubf = -1.0;
  int capped = -1;
};

// The generation's progress line (none without options): the cycles so far, and a rough
// share of the work: each phase fills its slice [f0, f1] by its cycle budget.
class GenProgress {
 public:
  GenProgress(const ProgressOptions* o, size_t discs) : discs_(discs) {
    if (!o) return;
    ProgressOptions opt = *o;
    opt.prefix = "specimen generation: ";
    opt.counter.clear();
    opt.check_every = 1;  // a cycle of a large specimen is long; the clock is cheap
    p_ = std::make_unique<Progress>("discs", "", opt);
  }
  void phase(double f0, double f1, int budget) {
    f0_ = f0;
    f1_ = f1;
    budget_ = std::max(1, budget);
    done_ = 0;
  }
  void cycle() {
    ++cycles_;
    ++done_;
    tick();
  }
  void tick() {
    if (p_)
      p_->update(cycles_, double(discs_), 0,
                 f0_ + (f1_ - f0_) * std::min(1.0, double(done_) / double(budget_)));
  }
  void set_discs(size_t n) { discs_ = n; }
  void finish() {
    if (p_) p_->finish(cycles_, double(discs_), 0);
  }

 private:
  std::unique_ptr<Progress> p_;
  size_t discs_;
  int64_t cycles_ = 0;
  double f0_ = 0, f1_ = 1;
  int budget_ = 1, done_ = 0;
};

// Engine::run(n), one step at a time so that the progress line moves.
void run_cycles(Engine& e, int n, GenProgress& g) {
  for (int k = 0; k < n; ++k) {
    e.step();
    g.cycle();
  }
}

// Cycles in blocks until the unbalanced force ratio is below the threshold.
int equilibrate(Engine& e, double tol, int max_cycles, GenProgress& g, CyclingEnd& end) {
  int done = 0;
  while (done < max_cycles) {
    run_cycles(e, 100, g);
    done += 100;
    end.ubf = ubf_ratio(e.model());
    end.capped = 1;
    if (end.ubf < tol) {
      end.capped = 0;
      break;
    }
  }
  return done;
}

// Gap from disc k to wall w (distance minus radius) [m].
double wall_gap(const Model& m, size_t k, const Wall& wl) {
  const auto q =
      wl.shape == WallShape::kSegment
          ? kernels::closest_on_segment(m.p.x[k], m.p.y[k], wl.ax, wl.ay, wl.bx, wl.by)
          : kernels::closest_on_arc(m.p.x[k], m.p.y[k], wl.cx, wl.cy, wl.rho, wl.a0, wl.a1);
  return std::sqrt(q.d2) - m.p.r[k];
}

// Contacts per disc (disc-disc from the pair list, and walls) with gap below tol.
std::vector<int> contact_counts(const Model& m, double tol, bool walls) {
  std::vector<int> n(m.p.size(), 0);
  const ContactList& c = m.contacts;
  for (size_t k = 0; k < c.size(); ++k) {
    const uint32_t i = c.i[k], j = c.j[k];
    const double g = std::hypot(m.p.x[j] - m.p.x[i], m.p.y[j] - m.p.y[i]) - m.p.r[i] - m.p.r[j];
    if (g < tol) ++n[i], ++n[j];
  }
  if (walls)
    for (size_t k = 0; k < m.p.size(); ++k)
      for (const Wall& wl : m.walls.walls)
        if (wall_gap(m, k, wl) < tol) ++n[k];
  return n;
}

// The gaps from disc k to the other discs (std::hypot's) and to the walls that can be among
// its three smallest. A plain sqrt, a few ulps from hypot and several times cheaper, screens
// the discs first: hypot runs only within a margin, far wider than those ulps, of the
// screen's third smallest, so the three smallest gaps are the same bits as over all discs.
void near_gaps(const Model& m, size_t k, std::vector<double>& screen, std::vector<double>& gaps) {
  const ParticleState& p = m.p;
  const size_t n = p.size();
  screen.resize(n);
  double a = HUGE_VAL, b = HUGE_VAL, c = HUGE_VAL, rmax = 0.0;  // the three smallest, a <= b <= c
  for (size_t j = 0; j < n; ++j) {
    const double dx = p.x[j] - p.x[k], dy = p.y[j] - p.y[k];
    const double g = j == k ? HUGE_VAL : std::sqrt(dx * dx + dy * dy) - p.r[j] - p.r[k];
    screen[j] = g;
    rmax = std::max(rmax, p.r[j]);
    if (g >= c) continue;
    c = g;
    if (c < b) std::swap(b, c);
    if (b < a) std::swap(a, b);
  }
  const double limit = c + 1e-8 * (std::abs(c) + 2.0 * rmax);
  gaps.clear();
  for (size_t j = 0; j < n; ++j)
    if (j != k && screen[j] <= limit)
      gaps.push_back(std::hypot(p.x[j] - p.x[k], p.y[j] - p.y[k]) - p.r[j] - p.r[k]);
  for (const Wall& wl : m.walls.walls) gaps.push_back(wall_gap(m, k, wl));
}

// Grows each floater by its third-smallest gap so that it touches three bodies,
// unless that would grow it by more than cap x its radius. Returns the number grown.
int grow_floaters(Model& m, const std::vector<int>& counts, double rho, double extra, double cap,
                  GenProgress& g) {
  int grown = 0;
  std::vector<double> gaps, screen;
  for (size_t k = 0; k < m.p.size(); ++k) {
    if (counts[k] >= 3) continue;
    g.tick();  // each floater searches all discs: long for a large specimen
    near_gaps(m, k, screen, gaps);
    if (gaps.size() < 3) continue;  // fewer than three bodies to touch
    std::partial_sort(gaps.begin(), gaps.begin() + 3, gaps.end());
    if (gaps[2] > cap * m.p.r[k]) continue;
    set_radius(m.p, k, m.p.r[k] + std::max(0.0, gaps[2]) + extra, rho, m.params.sim.thickness);
    ++grown;
  }
  return grown;
}

// Shrinks all radii uniformly until the isotropic stress is below the set level.
// The strain estimate uses a bulk modulus of ~0.15 kn / t (measured on these
// frictionless packings near jamming; a hexagonal lattice would give 0.43 kn / t).
int relax_stress(Engine& e, const SpecimenSpec& s, double area, int budget, GenProgress& g,
                 CyclingEnd& end) {
  Model& m = e.model();
  int cycles = 0;
  for (int round = 0; round < 8 && cycles < budget; ++round) {
    const double sig = isotropic_stress(m, area);
    if (sig < s.stress_level) break;
    const double bulk = 0.15 * s.kn / m.params.sim.thickness;
    const double eps = 0.8 * (sig - 0.5 * s.stress_level) / (2.0 * bulk);
    for (size_t k = 0; k < m.p.size(); ++k)
      set_radius(m.p, k, m.p.r[k] * (1.0 - eps), s.density, m.params.sim.thickness);
    e.invalidate();
    cycles += equilibrate(e, s.ubf_ratio, std::min(1000, budget - cycles), g, end);
    if (std::getenv("ROCKCUT_SPECIMEN_DEBUG"))
      std::fprintf(stderr, "relax round %d: stress %.4g -> %.4g MPa, shrink %.3g, ubf %.3g\n",
                   round, sig * 1e-6, isotropic_stress(m, area) * 1e-6, eps, ubf_ratio(m));
  }
  return cycles;
}

void validate_spec(const SpecimenSpec& s) {
  auto bad = [](const std::string& what) { throw std::runtime_error("specimen: " + what); };
  if (!(s.rmin > 0.0 && s.rmax >= s.rmin)) bad("need 0 < rmin <= rmax");
  if (!(s.porosity > 0.0 && s.porosity < 0.5)) bad("porosity must be in (0, 0.5)");
  const double span =
      s.shape == SpecimenShape::kRectangle ? std::min(s.width, s.height) : s.diameter;
  if (!(span > 8.0 * s.rmax)) bad("box must span at least 8 largest radii");
  if (!(s.kn > 0.0 && s.density > 0.0)) bad("kn and density must be positive");
}

}  // namespace

Specimen make_specimen(const SpecimenSpec& spec, uint64_t seed, const ProgressOptions* progress) {
  validate_spec(spec);
  const double t0 = omp_get_wtime();
  std::mt19937_64 rng(seed);
  Model m;
  Material gen;
  gen.density = spec.density;
  gen.kn = gen.ks = spec.kn;
  gen.mu = 0.0;
  m.params.materials.push_back(gen);
  // Random placement leaves deep overlaps that launch discs at first: a wide skin
  // and a smaller step keep that start inside the stability guard.
  m.params.sim.skin_fraction = 1.0;
  m.params.sim.dt_safety = 0.5;
  m.params.sim.guard_overlap = 1.5;  // random placement overlaps deeply by design
  box_walls(m, spec);
  const double shrink0 = 0.45;
  place_discs(m, spec, rng, shrink0);
  const size_t n = m.p.size();
  GenProgress g(progress, n);
  std::vector<double> r_final(m.p.r);
  for (double& r : r_final) r /= shrink0;
  auto eng = std::make_unique<Engine>(m);
  Engine& e = *eng;
  // Radius expansion in ten stages (one jump would explode), then equilibrium.
  int cycles = 0;
  g.phase(0.0, 0.25, 1500);
  for (int stage = 1; stage <= 10; ++stage) {
    const double f = shrink0 + (1.0 - shrink0) * stage / 10.0;
    for (size_t k = 0; k < n; ++k)
      set_radius(m.p, k, r_final[k] * f, spec.density, m.params.sim.thickness);
    e.invalidate();
    run_cycles(e, 150, g);
    cycles += 150;
  }
  const double area = box_area(spec);
  CyclingEnd end;
  g.phase(0.25, 0.4, spec.max_cycles / 4);
  cycles += equilibrate(e, spec.ubf_ratio, spec.max_cycles / 4, g, end);
  if (std::getenv("ROCKCUT_SPECIMEN_DEBUG"))
    std::fprintf(stderr, "expanded: %d cycles, stress %.4g MPa, ubf %.3g\n", cycles,
                 isotropic_stress(m, area) * 1e-6, ubf_ratio(m));
  g.phase(0.4, 0.6, spec.max_cycles / 2);
  cycles += relax_stress(e, spec, area, spec.max_cycles / 2, g, end);

  Specimen out;
  out.spec = spec;
  out.seed = seed;
  const double tol = spec.gap_tol * 0.5 * (spec.rmin + spec.rmax);
  int grown = 0, removed = 0;
  // Floaters grown to touch three bodies, then the stress they add is relaxed again;
  // each round fills more of the rattlers' cages.
  for (int round = 0; round < 3; ++round) {
    g.phase(0.6 + 0.08 * round, 0.68 + 0.08 * round, 3800);
    e.invalidate();
    e.step();
    const std::vector<int> cnt0 = contact_counts(m, tol, true);
    if (std::getenv("ROCKCUT_SPECIMEN_DEBUG")) {
      int f = 0, z = 0;
      for (int c : cnt0) f += c < 3, z += c == 0;
      std::fprintf(stderr, "floater round %d: %d floaters (%d free) of %zu\n", round, f, z,
                   cnt0.size());
    }
    const int gr = grow_floaters(m, cnt0, spec.density, 0.0, 0.3, g);
    if (gr == 0) break;
    grown += gr;
    e.invalidate();
    cycles += 1 + equilibrate(e, spec.ubf_ratio, 800, g, end);
    cycles += relax_stress(e, spec, area, 3000, g, end);
  }
  // Final pass without cycling: each remaining floater grows to touch its third
  // nearest body (so it is bonded at three points); one that would need more than
  // 2% growth (a locked-in overlap too large for the bonds) is removed, and the neighbours that
  // leaves short grow next pass.
  Scratch scratch;
  g.phase(0.84, 1.0, 8);
  for (int pass = 0; pass < 8; ++pass) {
    rebuild_neighbours(m, scratch);
    grown += grow_floaters(m, contact_counts(m, tol, true), spec.density, 0.5 * tol, 0.02, g);
    rebuild_neighbours(m, scratch);
    const std::vector<int> cnt = contact_counts(m, tol, true);
    std::vector<char> keep(m.p.size());
    size_t kept = 0;
    for (size_t k = 0; k < m.p.size(); ++k) kept += (keep[k] = cnt[k] >= 3);
    if (kept == m.p.size()) break;
    removed += int(m.p.size() - kept);
    m.p.compact(keep);
    g.set_discs(m.p.size());
    g.cycle();
    m.contacts = ContactList();
    m.wall_contacts = WallContactList();
  }
  // One step for the contact forces of the final state (positions as they were).
  {
    const std::vector<double> x = m.p.x, y = m.p.y;
    m.need_rebuild = true;
    eng = std::make_unique<Engine>(m);
    eng->step();
    m.p.x = x;
    m.p.y = y;
  }
  out.report.residual_stress = isotropic_stress(m, area);
  out.report.ubf_ratio = ubf_ratio(m);
  out.report.ubf_cycled = end.ubf;
  out.report.cycling_capped = end.capped;
  out.x = m.p.x;
  out.y = m.p.y;
  out.r = m.p.r;
  SpecimenReport& rep = out.report;
  rep.discs = out.size();
  double solid = 0.0;
  rep.rmin = 1e300;
  for (double r : out.r) {
    solid += M_PI * r * r;
    rep.rmin = std::min(rep.rmin, r);
    rep.rmax = std::max(rep.rmax, r);
    rep.rmean += r / double(out.size());
  }
  rep.porosity = 1.0 - solid / area;
  const std::vector<int> cnt = contact_counts(m, tol, false);
  double csum = 0.0;
  for (int c : cnt) csum += c;
  rep.coordination = csum / double(out.size());
  rep.cycles = cycles;
  rep.floaters_grown = grown;
  rep.floaters_removed = removed;
  rep.seconds = omp_get_wtime() - t0;
  g.finish();
  return out;
}

SpecimenEstimate estimate_specimen(const SpecimenSpec& s) {
  // Radii uniform in [rmin, rmax]: E[r^2] = (rmin^2 + rmin rmax + rmax^2) / 3.
  const double er2 = (s.rmin * s.rmin + s.rmin * s.rmax + s.rmax * s.rmax) / 3.0;
  SpecimenEstimate e;
  e.discs = (1.0 - s.porosity) * box_area(s) / (M_PI * er2);
  if (!std::isfinite(e.discs) || e.discs < 0) e.discs = HUGE_VAL;
  e.bytes = e.discs * kBytesPerDisc;
  return e;
}

std::string describe_estimate(double discs, double bytes) {
  char buf[160];
  auto big = [](double v, const char* unit) {
    char b[64];
    if (v >= 1e9)
      std::snprintf(b, sizeof b, "%.3g billion%s", v / 1e9, unit);
    else if (v >= 1e6)
      std::snprintf(b, sizeof b, "%.3g million%s", v / 1e6, unit);
    else
      std::snprintf(b, sizeof b, "%.0f%s", v, unit);
    return std::string(b);
  };
  const bool gb = bytes >= 1e9;
  std::snprintf(buf, sizeof buf, "about %s (about %.3g %s of memory)", big(discs, " discs").c_str(),
                gb ? bytes / 1e9 : bytes / 1e6, gb ? "GB" : "MB");
  return buf;
}

std::string specimen_size_problem(const SpecimenSpec& spec, double max_discs) {
  const SpecimenEstimate e = estimate_specimen(spec);
  if (e.discs <= max_discs) return "";
  char lim[32];
  std::snprintf(lim, sizeof lim, "%.0f", max_discs);
  return "the specimen needs " + describe_estimate(e.discs, e.bytes) + ", above the limit of " +
         lim + " discs";
}

Specimen specimen_from_cache(const std::string& path, const SpecimenSpec& spec, uint64_t seed,
                             const ProgressOptions* progress) {
  if (path.empty()) return make_specimen(spec, seed, progress);
  std::error_code ec;
  if (std::filesystem::exists(path, ec)) {
    Specimen s;
    std::string why;
    if (load_specimen_cache(path, spec, seed, s, why)) return s;
    // A file that is no specimen is somebody's data: never overwrite it.
    std::ifstream in(path, std::ios::binary);
    std::string first;
    std::getline(in, first);
    if (first.rfind("rockcut-specimen ", 0) != 0)
      throw std::runtime_error("specimen cache '" + path +
                               "': exists and is not a rockcut specimen file; refusing to "
                               "overwrite it (name another file)");
    std::fprintf(stderr, "rockcut: specimen cache not used: %s; generating a new one\n",
                 why.c_str());
  }
  Specimen s = make_specimen(spec, seed, progress);
  const std::filesystem::path dir = std::filesystem::path(path).parent_path();
  if (!dir.empty()) std::filesystem::create_directories(dir);
  save_specimen(s, path);
  return s;
}

void add_specimen_discs(Model& m, const Specimen& s, uint16_t mat) {
  const double rho = m.params.materials.at(mat).density;
  for (size_t k = 0; k < s.size(); ++k)
    m.p.add(s.x[k], s.y[k], s.r[k], rho, m.params.sim.thickness, mat);
}

std::string specimen_report(const Specimen& s) {
  const SpecimenReport& r = s.report;
  char buf[640];
  std::snprintf(buf, sizeof buf,
                "discs %zu, porosity %.4f (target %.4f), coordination %.3f, radii %.4g..%.4g mm "
                "(mean %.4g mm), residual isotropic stress %.4g MPa, unbalanced force ratio "
                "%.2e, cycles %d, floaters grown %d removed %d, %.2f s",
                r.discs, r.porosity, s.spec.porosity, r.coordination, r.rmin * 1e3, r.rmax * 1e3,
                r.rmean * 1e3, r.residual_stress * 1e-6, r.ubf_ratio, r.cycles, r.floaters_grown,
                r.floaters_removed, r.seconds);
  return std::string(buf) + "; equilibrium " + specimen_equilibrium_note(s);
}

bool specimen_in_equilibrium(const Specimen& s) { return s.report.ubf_ratio < s.spec.ubf_ratio; }

std::string specimen_equilibrium_note(const Specimen& s) {
  const SpecimenReport& r = s.report;
  char buf[512];
  if (specimen_in_equilibrium(s)) {
    std::snprintf(buf, sizeof buf, "reached: unbalanced-force ratio %.3g below the target %.3g",
                  r.ubf_ratio, s.spec.ubf_ratio);
  } else if (r.cycling_capped < 0) {
    std::snprintf(buf, sizeof buf,
                  "not reached: unbalanced-force ratio %.3g against the target %.3g (a specimen "
                  "file without the record of its cycling)",
                  r.ubf_ratio, s.spec.ubf_ratio);
  } else if (r.cycling_capped == 1) {
    std::snprintf(buf, sizeof buf,
                  "not reached: the last cycling ran out of its cycles at a ratio of %.3g "
                  "against the target %.3g (%d cycles in all), and the final floater pass (%d "
                  "grown, %d removed, without cycling) left %.3g",
                  r.ubf_cycled, s.spec.ubf_ratio, r.cycles, r.floaters_grown, r.floaters_removed,
                  r.ubf_ratio);
  } else {
    std::snprintf(buf, sizeof buf,
                  "not reached at the end: the cycling reached a ratio of %.3g (target %.3g), "
                  "then the final floater pass grew or removed discs without cycling (%d grown, "
                  "%d removed in all), which left %.3g",
                  r.ubf_cycled, s.spec.ubf_ratio, r.floaters_grown, r.floaters_removed,
                  r.ubf_ratio);
  }
  return buf;
}

}  // namespace rockcut
