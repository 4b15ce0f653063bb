// rockcut: verification of a bonded regular lattice (elastic constants, wave speed) and
// of energy conservation.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "io/csv_table.hpp"
#include "io/results_h5.hpp"
#include "kernels/contact_laws.hpp"
#include "studies/verification_checks.hpp"

namespace rockcut {
namespace {

using kernels::series;

// Lame constants of a hexagonal lattice of contact stiffnesses Kn, Ks (normal and shear
// springs, every disc a centre of symmetry, so the deformation is affine), thickness t:
// lambda = sqrt(3)/4 (Kn - Ks)/t, mu = sqrt(3)/4 (Kn + Ks)/t (tests/drivers/test_labtests.cpp).
struct HexLattice {
  double Kn, Ks, t, spacing, mass;
  double E() const { return 2 * std::sqrt(3.0) * Kn * (Kn + Ks) / ((3 * Kn + Ks) * t); }
  double nu() const { return (Kn - Ks) / (3 * Kn + Ks); }
  // P-wave (lambda + 2 mu) over the density m / (sqrt(3)/2 d^2 t).
  double p_wave_speed() const { return spacing * std::sqrt(3 * (3 * Kn + Ks) / (8 * mass)); }
};

HexLattice hex_lattice(const CaseParams& p, const CaseRun& run) {
  const Config& cfg = *run.cfg;
  const Model& m = *run.start;
  if (cfg.str("lattice.kind") != "hex" || cfg.num("lattice.jitter") != 0)
    p.fail("the lattice checks need lattice.kind = \"hex\" without jitter");
  if (m.params.materials.size() != 1) p.fail("the lattice checks need one material");
  const Material& mat = m.params.materials[0];
  const double r = cfg.num("lattice.r_mm") * 1e-3;
  const double d = cfg.num("lattice.spacing_mm") > 0 ? cfg.num("lattice.spacing_mm") * 1e-3 : 2 * r;
  return {series(mat.kn, mat.kn), series(mat.ks, mat.ks), m.params.sim.thickness, d, m.p.m[0]};
}

// Least-squares u = c0 + c1 x + c2 y.
std::array<double, 3> affine_fit(const std::vector<double>& x, const std::vector<double>& y,
                                 const std::vector<double>& u) {
  std::vector<std::array<double, 3>> basis;
  for (size_t k = 0; k < x.size(); ++k) basis.push_back({1, x[k], y[k]});
  return least_squares3(basis, u);
}

}  // namespace

// A hexagonal lattice between two frictionless walls, the group p.group moving slowly in:
// the stress from the wall force over the lattice width (nx spacings), the strains from an
// affine fit of the displacements of the discs in the middle half of the lattice.
std::vector<VerificationRow> check_lattice_elastic(const CaseParams& p, const CaseRun& run) {
  const HexLattice h = hex_lattice(p, run);
  const ResultsReader rd(run.out + "/results.h5");
  if (rd.frames() < 2) p.fail(run.out + "/results.h5 needs the first and the last state");
  const ResultsFrame a = rd.frame(0), b = rd.frame(rd.frames() - 1);
  const auto [x0, x1] = std::minmax_element(a.x.begin(), a.x.end());
  const auto [y0, y1] = std::minmax_element(a.y.begin(), a.y.end());
  std::vector<double> x, y, ux, uy;
  for (size_t k = 0; k < a.x.size(); ++k) {
    if (std::fabs(a.x[k] - 0.5 * (*x0 + *x1)) > 0.25 * (*x1 - *x0)) continue;
    if (std::fabs(a.y[k] - 0.5 * (*y0 + *y1)) > 0.25 * (*y1 - *y0)) continue;
    x.push_back(a.x[k]);
    y.push_back(a.y[k]);
    ux.push_back(b.x[k] - a.x[k]);
    uy.push_back(b.y[k] - a.y[k]);
  }
  const std::array<double, 3> cx = affine_fit(x, y, ux), cy = affine_fit(x, y, uy);
  const double exx = cx[1], eyy = cy[2];
  const CsvTable walls(run.out + "/walls.csv");
  const double fy = walls.number(walls.rows() - 1, p.group + "_fy_N");
  const double width = double(run.cfg->integer("lattice.nx")) * h.spacing;
  const double sigma = std::fabs(fy) / (width * h.t);
  return {compare(run, p, "E_Pa", "2 sqrt(3) Kn (Kn + Ks) / ((3 Kn + Ks) t)", h.E(),
                  sigma / std::fabs(eyy)),
          compare(run, p, "poisson", "(Kn - Ks) / (3 Kn + Ks)", h.nu(), -exx / eyy)};
}

// A hexagonal lattice held in y, driven in x by the first wall at speed v0: the front
// (where the disc velocity first reaches v0 / 3, the level at which the dispersive front
// of a discrete chain crosses x = c t) goes from the first probe disc to the second at
// the P-wave speed sqrt((lambda + 2 mu) / rho).
std::vector<VerificationRow> check_wave_speed(const CaseParams& p, const CaseRun& run) {
  const HexLattice h = hex_lattice(p, run);
  const Model& m = *run.start;
  for (uint8_t f : m.p.fix)
    if (!(f & kFixY)) p.fail("the wave check needs every disc fixed in y (lattice.fix)");
  if (m.walls.walls.empty()) p.fail("the wave check needs a driving wall");
  const double v0 = std::hypot(m.walls.walls[0].vx, m.walls.walls[0].vy);
  const std::vector<size_t> d = p.discs(m, 2);
  const CsvTable csv(run.out + "/trajectory.csv");
  double arrival[2] = {-1, -1};
  double prev_t[2] = {0, 0}, prev_v[2] = {0, 0};
  for (size_t r = 0; r < csv.rows(); ++r) {
    const uint32_t id = csv.id(r, "id");
    for (int q = 0; q < 2; ++q) {
      if (id != m.p.id[d[q]] || arrival[q] >= 0) continue;
      const double t = csv.number(r, "time_s"), v = std::fabs(csv.number(r, "vx_m_s"));
      if (v >= v0 / 3)
        arrival[q] = prev_t[q] + (t - prev_t[q]) * (v0 / 3 - prev_v[q]) / (v - prev_v[q]);
      prev_t[q] = t;
      prev_v[q] = v;
    }
  }
  if (arrival[0] < 0 || arrival[1] < 0) p.fail("the front did not reach both probes; run longer");
  const double c = std::fabs(m.p.x[d[1]] - m.p.x[d[0]]) / (arrival[1] - arrival[0]);
  return {
      compare(run, p, "p_wave_speed_m_s", "d sqrt(3 (3 Kn + Ks) / (8 m))", h.p_wave_speed(), c)};
}

// Kinetic plus strain energy of an undamped, frictionless scene with static walls is
// conserved: its relative change from the first history row after step 0 to the last.
std::vector<VerificationRow> check_energy_drift(const CaseParams& p, const CaseRun& run) {
  const Model& m = *run.start;
  if (m.params.sim.damping != DampingKind::kNone)
    p.fail("the energy check needs sim.damping = none");
  const CsvTable h(run.out + "/history.csv");
  size_t first = 0;
  while (first < h.rows() && h.number(first, "step") <= 0) ++first;
  if (first + 1 >= h.rows()) p.fail("history.csv has too few rows");
  auto energy = [&](size_t r) { return h.number(r, "kinetic_J") + h.number(r, "strain_J"); };
  const double e0 = energy(first), e1 = energy(h.rows() - 1);
  return {compare(run, p, "energy_change", "0 (kinetic + strain conserved)", 0.0, (e1 - e0) / e0)};
}

// A scene with output.energy: its balance error over the boundary work (summary.json),
// expected 0; the run must break bonds and do work, or the check says nothing.
std::vector<VerificationRow> check_energy_balance(const CaseParams& p, const CaseRun& run) {
  if (!run.cfg->flag("output.energy")) p.fail("the energy check needs output.energy = true");
  std::ifstream in(run.out + "/summary.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  const nlohmann::json& e = j.at("energy");
  const double w = e.at("boundary_work_J"), b = e.at("balance_error_J");
  if (!(w > 0)) p.fail("the walls did no work");
  if (j.at("cracks").at("total").get<int>() == 0)
    p.fail("no bond broke: the check would miss bond_break");
  return {compare(run, p, "balance_over_boundary_work",
                  "0 (input = stored + dissipated + released)", 0.0, b / w)};
}

}  // namespace rockcut
