// rockcut: laboratory tests against the analytical moduli of a bonded hexagonal lattice.
#include <gtest/gtest.h>

#include <cmath>

#include "drivers/labtests.hpp"
#include "drivers/scene.hpp"
#include "io/config.hpp"
#include "setup/specimen.hpp"

using namespace rockcut;

namespace {

// Hexagonal packing of equal discs (rows along x, alternate rows offset by R) that
// exactly fills a rectangle: every neighbour pair touches at zero gap.
Specimen hex_lattice(int nx, int ny, double R) {
  Specimen s;
  const double dy = std::sqrt(3.0) * R;
  for (int row = 0; row < ny; ++row)
    for (int col = 0; col < nx; ++col) {
      s.x.push_back(R + 2.0 * R * col + (row % 2 ? R : 0.0));
      s.y.push_back(R + dy * row);
      s.r.push_back(R);
    }
  s.spec.shape = SpecimenShape::kRectangle;
  s.spec.width = 2.0 * R * nx + R;
  s.spec.height = 2.0 * R + dy * (ny - 1);
  s.spec.rmin = s.spec.rmax = R;
  s.report.rmean = R;
  s.report.discs = s.size();
  return s;
}

// A contact-bonded rock of the generation stiffness, its strengths scattered by 25 %.
Material bonded_rock() {
  Material mat;
  mat.kn = 4e10;
  mat.ks = mat.kn / 1.7;
  mat.mu = 0.5;
  mat.bond = BondModel::kContact;
  mat.tn_mean = 3e4;
  mat.tn_std = 7.5e3;
  mat.ts_mean = 6e4;
  mat.ts_std = 1.5e4;
  return mat;
}

}  // namespace

// Affine deformation is exact in the hexagonal lattice (every disc is a centre of
// inversion symmetry, so forces and moments balance). Strain energy per area with
// contact stiffnesses Kn, Ks, thickness t, three bond directions per disc:
//   W = [3/8 (Kn - Ks) (tr e)^2 + 3/4 (Kn + Ks) e:e] / (sqrt(3) t)
// so the Lame constants are lambda = sqrt(3)/4 (Kn - Ks)/t, mu = sqrt(3)/4 (Kn + Ks)/t,
// and the in-plane Young's modulus and Poisson's ratio are
//   E  = 2 sqrt(3) Kn (Kn + Ks) / ((3 Kn + Ks) t)      (Ks = 0: 2 Kn / (sqrt(3) t))
//   nu = (Kn - Ks) / (3 Kn + Ks).
// The platen gap also includes the two disc-platen contacts of each column, in series.
TEST(LabTests, HexLatticeModulusAndPoisson) {
  const double R = 0.5e-3;
  const int nx = 40, ny = 36;
  const Specimen s = hex_lattice(nx, ny, R);
  Material mat;
  mat.kn = 4e10;
  mat.ks = mat.kn / 2.5;
  mat.mu = 0.5;
  mat.bond = BondModel::kContact;
  mat.tn_mean = mat.ts_mean = 1e6;
  LabOptions o;
  o.unbreakable = true;
  o.stop_stress = 20e6;
  o.platen_speed = 0.02;
  o.settle_steps = 0;
  o.record_every = 20;
  o.fit_lo = 0.3;
  o.fit_hi = 0.9;
  o.gap_tol = 1e-6 * R;
  o.max_steps = 40000;
  const UcsResult r = run_ucs(s, mat, o, 1);
  EXPECT_EQ(r.run.bonds, size_t((nx - 1) * ny + (2 * nx - 1) * (ny - 1)));
  const double Kn = 0.5 * mat.kn, Ks = 0.5 * mat.ks, t = 1.0;
  const double E = 2.0 * std::sqrt(3.0) * Kn * (Kn + Ks) / ((3.0 * Kn + Ks) * t);
  const double nu = (Kn - Ks) / (3.0 * Kn + Ks);
  const double Kw = 0.5 * mat.kn;  // disc and platen (kn each) in series
  const double Hc = std::sqrt(3.0) * R * (ny - 1), H = s.spec.height;
  const double compliance = Hc / E + 2.0 * s.spec.width * t / (nx * Kw);
  // The driver divides the force by the box width (2 R nx + R, the offset rows stick
  // out by R); the lattice that carries it is 2 R nx wide. The serrated free sides
  // leave a further ~1/nx of softening, inside the tolerance.
  const double E_platen = H / compliance * (2.0 * R * nx) / s.spec.width;
  EXPECT_NEAR(r.E / E_platen, 1.0, 0.03) << "E " << r.E << " lattice " << E;
  // Lateral strain from the side discs; the lattice strain there is the bulk one.
  // nu_measured = eps_lat / eps_platen = nu E_platen / E.
  EXPECT_NEAR(r.nu * E / E_platen, nu, 0.02) << "nu " << r.nu;
  EXPECT_EQ(r.tensile + r.shear, 0);
}

TEST(LabTests, UcsAndBrazilianOnRandomSpecimen) {
  SpecimenSpec sp;
  sp.width = 0.012;
  sp.height = 0.024;
  const Specimen s = make_specimen(sp, 5);
  const Material mat = bonded_rock();
  LabOptions o;
  o.platen_speed = 0.2;  // fast, to keep the test short; the rates are compared in docs/
  const UcsResult u = run_ucs(s, mat, o, 1);
  EXPECT_GT(u.ucs, 5e6);
  EXPECT_GT(u.E, 0.1 * mat.kn);
  EXPECT_LT(u.E, 0.6 * mat.kn);
  EXPECT_GT(u.nu, 0.0);  // rough on a 12 x 24 mm specimen (side discs spall)
  EXPECT_GT(u.tensile + u.shear, 10);
  EXPECT_LT(u.curve.back().stress, 0.8 * u.ucs);  // stopped post-peak
  EXPECT_GT(u.sigma_ci, 0.0);
  EXPECT_LT(u.sigma_ci, u.ucs);
  SpecimenSpec bp = sp;
  bp.shape = SpecimenShape::kCircle;
  bp.diameter = 0.016;
  const Specimen b = make_specimen(bp, 5);
  const BrazilianResult br = run_brazilian(b, mat, o, 1);
  EXPECT_NEAR(br.sigma_t, 2.0 * br.f_max / (M_PI * bp.diameter), 1e-6 * br.sigma_t);
  EXPECT_GT(br.sigma_t, 0.02 * u.ucs);
  EXPECT_LT(br.sigma_t, u.ucs);
  EXPECT_GT(br.tensile, 0);
}

// A material is calibrated with LabOptions' defaults and then used by the lab scenes:
// the two must load at the same rate and build the same packing, or a scene of a
// calibrated rock does not reproduce its calibration (they once differed by 2x).
TEST(LabTests, ScenesLoadAsCalibrationDoes) {
  register_builtin_scenes();
  const Schema& sc = schema_for("ucs", "test");
  double speed = -1.0;
  for (const KeySpec& k : sc)
    if (k.key == "lab.platen_speed_m_s") speed = std::stod(k.def);
  EXPECT_DOUBLE_EQ(speed, LabOptions{}.platen_speed);
  EXPECT_DOUBLE_EQ(SpecimenSpec{}.kn, kGenerationKn);
}

// Loading starts from the specimen settled free of walls, with the platens placed touching
// it: no preload (the generation box's walls left 11 MPa, 7 % of UCS, on rock 5). The
// fit windows of E and nu are recorded; the platen forces are in the curve.
TEST(LabTests, UcsStartsWithoutPreloadAndRecordsItsFits) {
  SpecimenSpec sp;
  sp.width = 0.012;
  sp.height = 0.024;
  const Specimen s = make_specimen(sp, 5);
  const Material mat = bonded_rock();
  LabOptions o;
  o.platen_speed = 0.2;
  o.sim.energy = true;
  const UcsResult u = run_ucs(s, mat, o, 1);
  EXPECT_LT(std::fabs(u.run.initial_load), 1e-6 * u.ucs) << "preload " << u.run.initial_load;
  // The loading's energy budget closes to under 1 % of the platens' work.
  ASSERT_TRUE(u.run.energy.contains("balance_error_over_boundary_work"));
  EXPECT_LT(std::fabs(u.run.energy["balance_error_over_boundary_work"].get<double>()), 0.01);
  EXPECT_GT(u.run.energy["bond_break_J"].get<double>(), 0.0);
  EXPECT_EQ(u.curve.back().energy.size(), 11u);
  EXPECT_GT(u.run.start_gap, 0.98 * sp.height);
  EXPECT_LT(u.run.start_gap, 1.02 * sp.height);
  EXPECT_GT(u.run.time, 0.0);
  EXPECT_GT(u.run.dt, 0.0);
  EXPECT_EQ(u.run.walls, 2u);
  EXPECT_GT(u.E_fit.points, 2u);
  EXPECT_DOUBLE_EQ(u.E_fit.lo, o.fit_lo);
  EXPECT_GE(u.E_fit.stress_lo, o.fit_lo * u.ucs);
  EXPECT_LE(u.E_fit.stress_hi, o.fit_hi * u.ucs);
  EXPECT_LT(u.E_fit.strain_lo, u.E_fit.strain_hi);
  EXPECT_GE(u.nu_fit.stress_lo, o.nu_fit_lo * u.ucs);
  EXPECT_GT(u.nu_fit.points, 2u);
  // The stress is the mean of the two platens' forces over the width.
  const UcsRow& row = u.curve[u.curve.size() / 2];
  EXPECT_NEAR(row.stress, 0.5 * (row.force_top - row.force_bottom) / sp.width, 1e-9 * row.stress);
}

// The integration settings (the scenes' sim.* keys) act on a lab test: a smaller timestep
// is a different run (it was bit-identical before they were passed on).
TEST(LabTests, SimKeysAct) {
  SpecimenSpec sp;
  sp.width = 0.01;
  sp.height = 0.02;
  const Specimen s = make_specimen(sp, 3);
  Material mat = bonded_rock();
  mat.tn_mean = mat.ts_mean = 1e12;  // no bond breaks
  LabOptions o;
  o.platen_speed = 0.2;
  o.settle_steps = 200;
  o.stop_stress = 5e6;
  const UcsResult a = run_ucs(s, mat, o, 1);
  o.sim.dt_safety = 0.4;
  const UcsResult b = run_ucs(s, mat, o, 1);
  EXPECT_NEAR(b.run.dt / a.run.dt, 0.5, 0.05);
  EXPECT_NE(a.E, b.E);
  EXPECT_GT(b.run.steps, a.run.steps);
}

namespace {

// s with a disc of radius R at (x, y) that touches nothing (every gap above R / 10), so
// no bond holds it.
Specimen with_loose_disc(Specimen s, double x, double y, double R) {
  for (size_t k = 0; k < s.size(); ++k)
    EXPECT_GT(std::hypot(s.x[k] - x, s.y[k] - y) - s.r[k] - R, 0.1 * R) << "disc " << k;
  s.x.push_back(x);
  s.y.push_back(y);
  s.r.push_back(R);
  s.report.discs = s.size();
  return s;
}

double top_of(const Specimen& s) {
  double hi = -1e300;
  for (size_t k = 0; k < s.size(); ++k) hi = std::max(hi, s.y[k] + s.r[k]);
  return hi;
}

}  // namespace

// A loose grain beside the top of the specimen, reaching half its radius above it: the
// top platen, placed touching the bonded body, would start inside it (one such disc made a
// 405 MPa "UCS" of a 58 MPa rock). The test leaves it out, so both results are those of the
// specimen without it, bit for bit, and say that one disc was left out.
TEST(LabTests, LooseDiscPastTheBodyIsLeftOut) {
  SpecimenSpec sp;
  sp.width = 0.012;
  sp.height = 0.024;
  const Specimen s = make_specimen(sp, 5);
  const Material mat = bonded_rock();
  LabOptions o;
  o.platen_speed = 0.2;
  const double R = 0.5e-3;
  double xmax = -1e300;
  for (size_t k = 0; k < s.size(); ++k) xmax = std::max(xmax, s.x[k] + s.r[k]);
  const Specimen s2 = with_loose_disc(s, xmax + 1.2 * R, top_of(s) - 0.5 * R, R);
  const UcsResult a = run_ucs(s, mat, o, 1), b = run_ucs(s2, mat, o, 1);
  EXPECT_EQ(a.run.loose_removed, 0);
  EXPECT_EQ(b.run.loose_removed, 1);
  EXPECT_EQ(b.run.discs, s.size());
  EXPECT_EQ(b.ucs, a.ucs);
  EXPECT_EQ(b.E, a.E);
  EXPECT_EQ(b.run.start_gap, a.run.start_gap);

  SpecimenSpec bp = sp;
  bp.shape = SpecimenShape::kCircle;
  bp.diameter = 0.016;
  const Specimen c = make_specimen(bp, 5);
  double xc = 0.0;
  for (size_t k = 0; k < c.size(); ++k) xc += c.x[k] / double(c.size());
  const Specimen c2 = with_loose_disc(c, xc + 0.25 * bp.diameter, top_of(c) - 0.5 * R, R);
  const BrazilianResult d = run_brazilian(c, mat, o, 1), e = run_brazilian(c2, mat, o, 1);
  EXPECT_EQ(e.run.loose_removed, 1);
  EXPECT_EQ(e.f_max, d.f_max);
  EXPECT_EQ(e.sigma_t, d.sigma_t);
}
