// rockcut: uniaxial compression and Brazilian tests.
#include "drivers/labtests.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "analysis/fragments.hpp"
#include "drivers/energy_report.hpp"
#include "engine/engine.hpp"
#include "engine/order.hpp"
#include "io/atomic_file.hpp"
#include "setup/bonds.hpp"

namespace rockcut {

double fit_slope(const std::vector<double>& x, const std::vector<double>& y) {
  const size_t n = x.size();
  if (n < 2) return 0.0;
  double mx = 0, my = 0;
  for (size_t k = 0; k < n; ++k) mx += x[k], my += y[k];
  mx /= double(n);
  my /= double(n);
  double sxy = 0, sxx = 0;
  for (size_t k = 0; k < n; ++k) {
    sxy += (x[k] - mx) * (y[k] - my);
    sxx += (x[k] - mx) * (x[k] - mx);
  }
  return sxx > 0.0 ? sxy / sxx : 0.0;
}

namespace {

// The discs of the specimen, bonded, in a fresh model.
void setup_model(Model& m, const Specimen& s, const Material& mat, const LabOptions& o,
                 uint64_t bond_seed) {
  if (o.threads > 0) omp_set_num_threads(o.threads);
  m.params.sim = o.sim;
  m.params.materials = {mat};
  add_specimen_discs(m, s, 0);
  const double tol = o.gap_tol >= 0.0 ? o.gap_tol : s.spec.gap_tol * s.report.rmean;
  Material bm = mat;
  if (bm.bond == BondModel::kNone) throw std::runtime_error("labtests: material has no bond model");
  install_bonds(m, bm, tol, bond_seed);
  if (o.unbreakable)
    for (size_t k = 0; k < m.bonds.size(); ++k) m.bonds.tn[k] = m.bonds.ts[k] = 1e300;
  reorder_spatially(m);  // speed only: the discs of a pair close in memory
}

// A horizontal platen at height y from xa to xb moving with vertical speed vy.
int add_platen(Model& m, const char* name, double xa, double xb, double y, double vy,
               const Material& mat, const LabOptions& o) {
  Wall w;
  w.shape = WallShape::kSegment;
  w.ax = xa;
  w.bx = xb;
  w.ay = w.by = y;
  w.vy = vy;
  w.kn = o.platen_kn_factor * mat.kn;
  w.ks = o.platen_kn_factor * mat.ks;
  w.mu = o.platen_mu;
  w.group = m.walls.group(name);
  m.walls.walls.push_back(w);
  return w.group;
}

void count_cracks(const Model& m, int& tensile, int& shear) {
  tensile = shear = 0;
  for (const CrackEvent& c : m.cracks) (c.type == CrackType::kTensile ? tensile : shear)++;
}

// Median x displacement of a set of discs from their positions x0: robust to a side
// disc that spalls off (a mean was thrown far by one flying disc at high ts/tn). The
// median of the displacements, not of the positions: positions differ by a radius from
// disc to disc, so their median jumps by far more than the micrometres measured.
double side_dx(const ParticleState& p, const std::vector<uint32_t>& set,
               const std::vector<double>& x0) {
  if (set.empty()) return 0.0;
  std::vector<double> dx(set.size());
  for (size_t k = 0; k < set.size(); ++k) dx[k] = p.x[set[k]] - x0[k];
  std::nth_element(dx.begin(), dx.begin() + dx.size() / 2, dx.end());
  return dx[dx.size() / 2];
}

std::vector<double> x_of(const ParticleState& p, const std::vector<uint32_t>& set) {
  std::vector<double> x(set.size());
  for (size_t k = 0; k < set.size(); ++k) x[k] = p.x[set[k]];
  return x;
}

// A fit window over the rows up to the peak whose stress lies in [lo, hi] x peak: the
// rows' axial strain and y (stress, or lateral strain) for fit_slope.
FitWindow fit_window(const UcsResult& r, size_t ipk, double lo, double hi, bool lateral,
                     std::vector<double>& x, std::vector<double>& y) {
  FitWindow w;
  w.lo = lo;
  w.hi = hi;
  const double peak = r.curve.empty() ? 0.0 : r.curve[ipk].stress;
  for (size_t k = 0; k <= ipk && k < r.curve.size(); ++k) {
    const UcsRow& row = r.curve[k];
    if (row.stress < lo * peak || row.stress > hi * peak) continue;
    if (w.points == 0) w.stress_lo = row.stress, w.strain_lo = row.strain_axial;
    w.stress_hi = row.stress;
    w.strain_hi = row.strain_axial;
    ++w.points;
    x.push_back(row.strain_axial);
    y.push_back(lateral ? row.strain_lateral : row.stress);
  }
  return w;
}

// E, nu (tangent fits over the windows before the peak) and the crack initiation stress.
void ucs_moduli(UcsResult& r, const LabOptions& o) {
  size_t ipk = 0;
  for (size_t k = 0; k < r.curve.size(); ++k)
    if (r.curve[k].stress > r.curve[ipk].stress) ipk = k;
  std::vector<double> ea, sg, na, nl;
  r.E_fit = fit_window(r, ipk, o.fit_lo, o.fit_hi, false, ea, sg);
  r.nu_fit = fit_window(r, ipk, o.nu_fit_lo, o.nu_fit_hi, true, na, nl);
  r.E = fit_slope(ea, sg);
  r.nu = fit_slope(na, nl);
  const int at_peak = r.curve.empty() ? 0 : r.curve[ipk].tensile + r.curve[ipk].shear;
  const int ci = std::max(1, int(std::ceil(0.01 * at_peak)));
  for (const UcsRow& row : r.curve)
    if (row.tensile + row.shear >= ci) {
      r.sigma_ci = row.stress;
      break;
    }
}

// Cycles the bonded specimen free of walls, so that the forces locked in by the
// generation are released by its own expansion; clears the cracks this makes (counted in
// run) and the velocities it leaves. Returns the vertical extent [bottom, top] of the discs
// still bonded to the specimen (a disc it shook loose does not move the platens).
std::pair<double, double> settle_free(Model& m, const LabOptions& o, LabRun& run) {
  {
    Engine e(m);
    e.run(o.settle_steps);
  }
  run.settle_cracks = int(m.cracks.size());
  run.settle_kinetic = kinetic_energy(m.p);
  m.cracks.clear();
  std::fill(m.p.vx.begin(), m.p.vx.end(), 0.0);
  std::fill(m.p.vy.begin(), m.p.vy.end(), 0.0);
  std::fill(m.p.w.begin(), m.p.w.end(), 0.0);
  m.step = 0;
  m.time = 0.0;
  m.need_rebuild = true;
  const std::vector<uint32_t> bonded = bonds_per_disc(m.bonds, m.p.size(), true);
  double lo = 1e300, hi = -1e300;
  for (size_t k = 0; k < m.p.size(); ++k) {
    if (bonded[k] == 0 && m.bonds.size() > 0) continue;
    lo = std::min(lo, m.p.y[k] - m.p.r[k]);
    hi = std::max(hi, m.p.y[k] + m.p.r[k]);
  }
  return {lo, hi};
}

// The discs that no intact bond holds and that reach past the bonded body's extent
// [lo, hi] in y, by specimen index (= disc id). A platen placed touching the body starts
// inside such a disc: one made a 405 MPa "UCS" at the first steps (rock 3, seed 5; 58 MPa
// with the disc left out), and the test then ran to its strain limit.
std::vector<uint32_t> loose_beyond(const Model& m, double lo, double hi) {
  const std::vector<uint32_t> bonded = bonds_per_disc(m.bonds, m.p.size(), true);
  std::vector<uint32_t> ids;
  for (size_t k = 0; k < m.p.size(); ++k)
    if (bonded[k] == 0 && (m.p.y[k] + m.p.r[k] > hi || m.p.y[k] - m.p.r[k] < lo))
      ids.push_back(m.p.id[k]);
  return ids;
}

// The model of the test, settled, and the extent of its bonded body. Loose discs past that
// extent are surface grains the packing left unbonded, not the specimen: the specimen is
// built again without them and settled from the start (their count is in run).
std::pair<double, double> settled_model(Model& m, const Specimen& s, const Material& mat,
                                        const LabOptions& o, uint64_t bond_seed, LabRun& run) {
  Specimen kept = s;
  run.loose_removed = 0;
  for (;;) {
    m = Model{};
    setup_model(m, kept, mat, o, bond_seed);
    run.discs = m.p.size();
    run.bonds = m.bonds.size();
    const std::pair<double, double> extent = settle_free(m, o, run);
    if (m.bonds.size() == 0) return extent;  // no body: every disc counts (settle_free)
    std::vector<uint32_t> drop = loose_beyond(m, extent.first, extent.second);
    if (drop.empty()) return extent;
    std::sort(drop.begin(), drop.end());
    Specimen next = kept;
    next.x.clear(), next.y.clear(), next.r.clear();
    for (uint32_t k = 0, d = 0; k < kept.size(); ++k) {
      if (d < drop.size() && drop[d] == k) {
        ++d;
        continue;
      }
      next.x.push_back(kept.x[k]), next.y.push_back(kept.y[k]), next.r.push_back(kept.r[k]);
    }
    next.report.discs = next.size();
    run.loose_removed += int(drop.size());
    kept = std::move(next);
  }
}

void finish_run(LabRun& run, const Model& m, int64_t step0, double t0) {
  run.steps = m.step - step0;
  run.time = m.time;
  run.dt = m.dt;
  run.walls = m.walls.walls.size();
  run.seconds = omp_get_wtime() - t0;
}

// Side discs: those within half a mean radius of the sides of the generation box, away
// from the platens (the middle 80 % of the height, as PFC's gauge discs).
void side_discs(const ParticleState& p, const Specimen& s, double ybot, double ytop,
                std::vector<uint32_t>& left, std::vector<uint32_t>& right) {
  const double band = 0.5 * s.report.rmean, H = ytop - ybot;
  const double x0 = s.spec.x0, W = s.spec.width;
  for (uint32_t k = 0; k < p.size(); ++k) {
    if (std::fabs(p.y[k] - 0.5 * (ybot + ytop)) > 0.4 * H) continue;
    if (p.x[k] - p.r[k] < x0 + band) left.push_back(k);
    if (p.x[k] + p.r[k] > x0 + W - band) right.push_back(k);
  }
}

}  // namespace

UcsResult run_ucs(const Specimen& s, const Material& mat, const LabOptions& o, uint64_t bond_seed) {
  if (s.spec.shape != SpecimenShape::kRectangle)
    throw std::runtime_error("labtests: the UCS test needs a rectangular specimen");
  const double t0 = omp_get_wtime();
  UcsResult r;
  Model m;
  const auto [ybot, ytop] = settled_model(m, s, mat, o, bond_seed, r.run);
  const SpecimenSpec& sp = s.spec;
  const double W = sp.width, thick = m.params.sim.thickness;
  const double H = ytop - ybot;
  r.run.start_gap = H;
  const int top = add_platen(m, "top", sp.x0 - W, sp.x0 + 2 * W, ytop, -o.platen_speed, mat, o);
  const int bot = add_platen(m, "bottom", sp.x0 - W, sp.x0 + 2 * W, ybot, o.platen_speed, mat, o);
  std::vector<uint32_t> left, right;
  side_discs(m.p, s, ybot, ytop, left, right);
  Engine e(m);
  const int64_t step0 = m.step;
  const std::vector<double> xl0 = x_of(m.p, left), xr0 = x_of(m.p, right);
  const Wall& wt = m.walls.walls[0];
  const Wall& wb = m.walls.walls[1];
  double peak = 0.0, first = -1.0;
  EnergyReport energy;
  while (m.step - step0 < o.max_steps) {
    e.step();
    energy.after_step(m);
    const double ft = m.walls.group_fy[top], fb = m.walls.group_fy[bot];
    const double stress = 0.5 * (ft - fb) / (W * thick);
    if (first < 0.0) first = r.run.initial_load = stress;
    const double eax = (H - (wt.ay - wb.ay)) / H;
    if (stress > peak) {
      peak = stress;
      r.strain_at_peak = eax;
    }
    if ((m.step - step0) % o.record_every != 0) continue;
    UcsRow row;
    row.step = m.step;
    row.strain_axial = eax;
    row.strain_lateral = (side_dx(m.p, right, xr0) - side_dx(m.p, left, xl0)) / W;
    row.stress = stress;
    row.force_top = ft;
    row.force_bottom = fb;
    if (m.params.sim.energy) row.energy = energy.row(m);
    count_cracks(m, row.tensile, row.shear);
    r.curve.push_back(row);
    if (o.stop_stress > 0.0 && stress >= o.stop_stress) break;
    if (eax > o.max_strain) break;
    // A post-peak drop counts only once the load is well above the first step's.
    if (peak > 5.0 * std::max(first, 0.0) && eax > r.strain_at_peak &&
        row.tensile + row.shear >= 10 && stress < o.stop_fraction * peak)
      break;
  }
  r.ucs = peak;
  ucs_moduli(r, o);
  count_cracks(m, r.tensile, r.shear);
  finish_run(r.run, m, step0, t0);
  if (m.params.sim.energy) r.run.energy = energy.summary(m);
  return r;
}

BrazilianResult run_brazilian(const Specimen& s, const Material& mat, const LabOptions& o,
                              uint64_t bond_seed) {
  if (s.spec.shape != SpecimenShape::kCircle)
    throw std::runtime_error("labtests: the Brazilian test needs a circular specimen");
  const double t0 = omp_get_wtime();
  BrazilianResult r;
  Model m;
  const auto [ybot, ytop] = settled_model(m, s, mat, o, bond_seed, r.run);
  const SpecimenSpec& sp = s.spec;
  const double D = sp.diameter, thick = m.params.sim.thickness;
  r.run.start_gap = ytop - ybot;
  const int top = add_platen(m, "top", sp.x0 - D, sp.x0 + D, ytop, -o.platen_speed, mat, o);
  const int bot = add_platen(m, "bottom", sp.x0 - D, sp.x0 + D, ybot, o.platen_speed, mat, o);
  Engine e(m);
  const int64_t step0 = m.step;
  const Wall& wt = m.walls.walls[0];
  const Wall& wb = m.walls.walls[1];
  double disp_at_peak = 0.0, first = -1.0;
  EnergyReport energy;
  while (m.step - step0 < o.max_steps) {
    e.step();
    energy.after_step(m);
    const double force = 0.5 * (m.walls.group_fy[top] - m.walls.group_fy[bot]);
    if (first < 0.0) first = r.run.initial_load = force;
    const double disp = r.run.start_gap - (wt.ay - wb.ay);
    if (force > r.f_max) {
      r.f_max = force;
      disp_at_peak = disp;
    }
    if ((m.step - step0) % o.record_every != 0) continue;
    BrazilianRow row{m.step, disp, force, 0, 0, {}};
    if (m.params.sim.energy) row.energy = energy.row(m);
    count_cracks(m, row.tensile, row.shear);
    r.curve.push_back(row);
    if (disp > o.max_strain * D) break;
    // Failure needs a crack network: a dip of the load alone is not a post-peak drop.
    if (r.f_max > 5.0 * std::max(first, 0.0) && disp > disp_at_peak &&
        row.tensile + row.shear >= 10 && force < o.stop_fraction * r.f_max)
      break;
  }
  r.sigma_t = 2.0 * r.f_max / (M_PI * D * thick);
  count_cracks(m, r.tensile, r.shear);
  finish_run(r.run, m, step0, t0);
  if (m.params.sim.energy) r.run.energy = energy.summary(m);
  return r;
}

namespace {

std::string energy_header() {
  std::string h;
  for (const std::string& c : EnergyReport::columns()) h += "," + c;
  return h;
}

std::string energy_values(const std::vector<double>& v) {
  std::string s;
  char buf[32];
  for (double x : v) {
    std::snprintf(buf, sizeof buf, ",%.9g", x);
    s += buf;
  }
  return s;
}

}  // namespace

void write_ucs_csv(const UcsResult& r, const std::string& path) {
  std::ostringstream f;
  const bool energy = !r.curve.empty() && !r.curve[0].energy.empty();
  f << "step,axial_strain,lateral_strain,axial_stress_Pa,tensile_cracks,shear_cracks,"
       "top_platen_force_N,bottom_platen_force_N"
    << (energy ? energy_header() : "") << "\n";
  char buf[256];
  for (const UcsRow& row : r.curve) {
    std::snprintf(buf, sizeof buf, "%lld,%.9g,%.9g,%.9g,%d,%d,%.9g,%.9g", (long long)row.step,
                  row.strain_axial, row.strain_lateral, row.stress, row.tensile, row.shear,
                  row.force_top, row.force_bottom);
    f << buf << energy_values(row.energy) << "\n";
  }
  write_file_atomic(path, f.str());
}

void write_brazilian_csv(const BrazilianResult& r, const std::string& path) {
  std::ostringstream f;
  const bool energy = !r.curve.empty() && !r.curve[0].energy.empty();
  f << "step,displacement_m,force_N,tensile_cracks,shear_cracks" << (energy ? energy_header() : "")
    << "\n";
  char buf[200];
  for (const BrazilianRow& row : r.curve) {
    std::snprintf(buf, sizeof buf, "%lld,%.9g,%.9g,%d,%d", (long long)row.step, row.displacement,
                  row.force, row.tensile, row.shear);
    f << buf << energy_values(row.energy) << "\n";
  }
  write_file_atomic(path, f.str());
}

}  // namespace rockcut
