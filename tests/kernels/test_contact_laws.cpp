// Analytical two-body tests of the contact laws (docs/dev/model.md, "Contacts",
// "Contact bond").
#include <gtest/gtest.h>

#include "tests/support/engine_fixture.hpp"

using namespace rockcut;
using rockcut::test::bond_pair;
using rockcut::test::make_model;

// Head-on collision, no damping: duration pi sqrt(m_eff / K_n), elastic rebound.
TEST(ContactLaws, TwoDiscCollisionPeriodAndRestitution) {
  Model m = make_model(1e8, 1e8);
  m.params.sim.dt_user = 2e-8;
  m.p.add(0, 0, 1e-3, 2700, 1, 0);
  m.p.add(2.0e-3 + 2e-6, 0, 1e-3, 2700, 1, 0);
  m.p.vx[0] = 1.0;
  m.p.vx[1] = -1.0;
  Engine e(m);
  double t_in = -1, t_out = -1;
  for (int s = 0; s < 100000 && t_out < 0; ++s) {
    e.step();
    const bool touching = m.contacts.size() > 0 && m.contacts.active(0);
    if (touching && t_in < 0) t_in = m.time;
    if (!touching && t_in >= 0) t_out = m.time;
  }
  ASSERT_GT(t_out, 0.0);
  const double meff = 0.5 * m.p.m[0], K = 0.5 * 1e8;
  EXPECT_NEAR((t_out - t_in) / (M_PI * std::sqrt(meff / K)), 1.0, 0.01);
  EXPECT_NEAR(-m.p.vx[0], 1.0, 1e-3);
  EXPECT_NEAR(m.p.vx[1], 1.0, 1e-3);
}

// Two touching discs, the right one pulled away at constant speed.
static Model pulled_pair(double vx, double vy, double overlap) {
  Model m = make_model(1e8, 4e7, 0.5);
  m.params.sim.dt_user = 1e-7;
  m.p.add(0, 0, 1e-3, 2700, 1, 0);
  m.p.add(2e-3 - overlap, 0, 1e-3, 2700, 1, 0);
  for (int k = 0; k < 2; ++k) m.p.fix[k] = kFixAll;
  m.p.vx[1] = vx;
  m.p.vy[1] = vy;
  return m;
}

TEST(ContactLaws, BondBreaksInTensionAtItsStrength) {
  const double v = 1e-2, tn = 100.0;
  Model m = pulled_pair(v, 0.0, 0.0);
  Engine e0(m);
  bond_pair(m, 0, 1, tn, 1e12);
  Engine e(m);
  double last_tension = 0.0;
  for (int s = 0; s < 100000 && m.cracks.empty(); ++s) {
    e.step();
    if (m.cracks.empty()) last_tension = -m.contacts.fn[0];
  }
  ASSERT_EQ(m.cracks.size(), 1u);
  EXPECT_EQ(m.cracks[0].type, CrackType::kTensile);
  const double kn = 0.5e8, df = kn * v * m.dt;  // force change in one step
  EXPECT_LE(last_tension, tn);
  EXPECT_GE(last_tension, tn - df - 1e-9);
  EXPECT_EQ(m.contacts.fn[0], 0.0);
  EXPECT_EQ(m.contacts.fs[0], 0.0);
  EXPECT_NEAR(m.cracks[0].length, 2e-3, 1e-15);
  // Released energy: the tensile spring at the break.
  EXPECT_NEAR(m.cracks[0].energy, 0.5 * tn * tn / kn, (tn * df + df * df) / kn);
  EXPECT_EQ(m.bonds.intact[0], 0);
}

TEST(ContactLaws, BondBreaksInShearThenSlidesWithFriction) {
  const double v = 1e-2, ts = 50.0, overlap = 2e-6;
  Model m = pulled_pair(0.0, v, overlap);
  Engine e0(m);
  bond_pair(m, 0, 1, 1e12, ts);
  Engine e(m);
  double last_shear = 0.0;
  for (int s = 0; s < 100000 && m.cracks.empty(); ++s) {
    e.step();
    if (m.cracks.empty()) last_shear = std::fabs(m.contacts.fs[0]);
  }
  ASSERT_EQ(m.cracks.size(), 1u);
  EXPECT_EQ(m.cracks[0].type, CrackType::kShear);
  const double ks = 2e7, df = ks * v * m.dt;
  EXPECT_LE(last_shear, ts);
  EXPECT_GE(last_shear, ts - df - 1e-9);
  // Keeps sliding: |F_s| = mu F_n.
  e.run(2000);
  ASSERT_GT(m.contacts.fn[0], 0.0);
  EXPECT_NEAR(std::fabs(m.contacts.fs[0]), 0.5 * m.contacts.fn[0], 1e-9 * m.contacts.fn[0]);
}

// A disc that cannot roll on a wall inclined at beta slides iff tan(beta) > mu.
static double slide_distance(double tan_beta) {
  const double mu = 0.5, g = 9.81, beta = std::atan(tan_beta), R = 1e-3;
  Model m = make_model(1e7, 1e7, mu);
  m.params.sim.damping = DampingKind::kLocal;
  m.params.sim.local_damping = 0.7;
  m.params.sim.gx = g * std::sin(beta);  // the slope is the x axis; gravity tilted
  m.params.sim.gy = -g * std::cos(beta);
  const double mass = 2700 * M_PI * R * R;
  const double kn = 1e7 * 1e9 / (1e7 + 1e9);
  m.p.add(0, R - mass * g * std::cos(beta) / kn, R, 2700, 1, 0);
  m.p.fix[0] = kFixRot;
  Wall w;
  w.ax = -1;
  w.ay = 0;
  w.bx = 1;
  w.by = 0;
  w.kn = w.ks = 1e9;
  w.mu = mu;
  w.group = m.walls.group("slope");
  m.walls.walls.push_back(w);
  Engine e(m);
  e.run(20000);
  return m.p.x[0];
}

TEST(ContactLaws, SlidesIffSlopeExceedsFrictionAngle) {
  const double stick = slide_distance(0.45), slide = slide_distance(0.55);
  // Sticking: only the elastic shear displacement (~ m g sin(beta) / K_s, under a micron).
  EXPECT_LT(std::fabs(stick), 2e-6);
  EXPECT_GT(slide, 1e-4);
}

// Equal discs spinning against each other roll without slip at the contact: a
// contact bond carries no moment, a parallel bond resists the relative rotation.
static double spin_after(BondModel model) {
  Model m = make_model(1e8, 4e7, 0.5);
  m.params.sim.dt_user = 1e-7;
  m.params.materials[0].pb_kn = 1e8 / 2e-3;
  m.params.materials[0].pb_ks = 4e7 / 2e-3;
  m.p.add(0, 0, 1e-3, 2700, 1, 0);
  m.p.add(2e-3, 0, 1e-3, 2700, 1, 0);
  m.p.w[0] = 10.0;
  m.p.w[1] = -10.0;
  Engine e0(m);
  bond_pair(m, 0, 1, 1e12, 1e12, model);
  Engine e(m);
  e.run(200);
  return m.p.w[0];
}

TEST(ContactLaws, ContactBondRollsFreelyParallelBondResists) {
  EXPECT_NEAR(spin_after(BondModel::kContact), 10.0, 1e-9);
  EXPECT_LT(spin_after(BondModel::kParallel), 9.0);
}
