// Extreme inputs: each runs stably with the automatic timestep (finite state,
// bounded energy) or stops at once with a clear Unstable diagnosis.
#include <gtest/gtest.h>

#include <random>

#include "tests/support/engine_fixture.hpp"

using namespace rockcut;
using rockcut::test::bond_pair;
using rockcut::test::make_model;

namespace {

// side x side discs of radius r_big (every `every`-th one of radius r_big / ratio) on a
// square lattice of pitch gap * 2 r_big, random speeds of `speed` m/s.
Model packing(int side, double r_big, double ratio, int every, double gap, double kn, double mu,
              double speed, uint64_t seed) {
  Model m = make_model(kn, 0.4 * kn, mu);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  const double s = gap * 2.0 * r_big;
  for (int a = 0; a < side; ++a)
    for (int b = 0; b < side; ++b) {
      const double r = (a * side + b) % every == 0 ? r_big / ratio : r_big;
      const size_t k = m.p.add((a + 0.5) * s, (b + 0.5) * s, r, 2700, 1, 0);
      m.p.vx[k] = speed * u(rng);
      m.p.vy[k] = speed * u(rng);
    }
  return m;
}

void add_box(Model& m, double x0, double y0, double x1, double y1, double k, double mu) {
  const double pts[5][2] = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}, {x0, y0}};
  for (int q = 0; q < 4; ++q) {
    Wall w;
    w.ax = pts[q][0];
    w.ay = pts[q][1];
    w.bx = pts[q + 1][0];
    w.by = pts[q + 1][1];
    w.kn = w.ks = k;
    w.mu = mu;
    w.group = m.walls.group(q == 2 ? "top" : "box");
    m.walls.walls.push_back(w);
  }
}

bool finite_state(const Model& m) {
  for (size_t k = 0; k < m.p.size(); ++k)
    if (!std::isfinite(m.p.x[k]) || !std::isfinite(m.p.vx[k]) || !std::isfinite(m.p.w[k]))
      return false;
  return true;
}

double total_energy(const Model& m) { return kinetic_energy(m.p) + strain_energy(m); }

// Runs `steps` and tracks the energy. Kinetic energy from half-step velocities is
// off phase with the strain energy, so at dt_safety 0.8 the sum oscillates by some
// percent; an unstable scheme instead grows it by orders of magnitude.
void expect_bounded(Model& m, int steps, double tol = 0.1) {
  Engine e(m);
  e.step();  // the strain energy is read from the forces of a step
  const double e0 = total_energy(m);
  double worst = 0.0;
  for (int k = 0; k < steps / 100; ++k) {
    e.run(100);
    ASSERT_TRUE(finite_state(m)) << "step " << m.step;
    worst = std::max(worst, total_energy(m) / e0 - 1.0);
  }
  EXPECT_LT(worst, tol) << "energy grew by " << worst * 100 << "%";
}

}  // namespace

TEST(Extreme, StiffnessTimesThousand) {
  Model m = packing(12, 1e-3, 1, 1, 1.0, 1e11, 0.0, 1.0, 1);
  expect_bounded(m, 2000);
}

TEST(Extreme, RadiusRatioTenToOne) {
  Model m = packing(14, 1e-3, 10, 3, 1.02, 1e8, 0.0, 2.0, 2);
  add_box(m, 0, 0, 14 * 2.04e-3, 14 * 2.04e-3, 1e8, 0.0);
  expect_bounded(m, 3000);
}

TEST(Extreme, TenMicronDiscs) {
  Model m = packing(12, 10e-6, 1, 1, 1.0, 1e6, 0.0, 0.1, 3);
  expect_bounded(m, 2000);
}

TEST(Extreme, TenMillimetreDiscs) {
  Model m = packing(12, 10e-3, 1, 1, 1.0, 1e9, 0.0, 2.0, 4);
  expect_bounded(m, 2000);
}

TEST(Extreme, ZeroDampingZeroFrictionConservesEnergy) {
  Model m = packing(16, 1e-3, 1, 1, 0.999, 1e8, 0.0, 1.0, 5);
  m.params.sim.dt_safety = 0.1;  // small step: the phase error is below 0.2%
  expect_bounded(m, 3000, 2e-3);
}

TEST(Extreme, FrictionTenDissipatesOnly) {
  Model m = packing(16, 1e-3, 1, 1, 0.999, 1e8, 10.0, 1.0, 6);
  for (size_t k = 0; k < m.p.size(); ++k) m.p.w[k] = 500.0 * ((k % 3) - 1.0);
  expect_bounded(m, 3000);
}

TEST(Extreme, OverlappingPlacementRelaxesWithoutBlowUp) {
  // Lattice pitch 1.6 r: every neighbour overlaps by 20% of its radius.
  Model m = packing(16, 1e-3, 1, 1, 0.8, 1e8, 0.5, 0.0, 7);
  Engine e(m);
  e.step();
  const double e0 = total_energy(m);
  e.run(3000);
  ASSERT_TRUE(finite_state(m));
  EXPECT_LE(total_energy(m), e0 * 1.01);
  EXPECT_GT(kinetic_energy(m.p), 0.0);  // it did push apart
}

// A pick-like wall at 10 m/s into a bonded packing: the timestep estimate caps the
// wall's travel per step at half the skin; the run is stable or stops with a diagnosis.
TEST(Extreme, FastWallIntoBondedPacking) {
  Model m = packing(16, 1e-3, 1, 1, 0.999, 1e9, 0.5, 0.0, 8);
  m.params.sim.damping = DampingKind::kLocal;
  Wall w;
  w.ax = -1e-3;
  w.ay = 34e-3;
  w.bx = 34e-3;
  w.by = 34e-3;
  w.kn = w.ks = 1e10;
  w.vy = -10.0;
  w.group = m.walls.group("pick");
  m.walls.walls.push_back(w);
  {
    Engine e0(m);  // builds the contact list for the bonds
  }
  for (size_t k = 0; k < m.contacts.size(); ++k)
    bond_pair(m, m.contacts.i[k], m.contacts.j[k], 1e3, 1e3);
  Engine e(m);
  EXPECT_LE(10.0 * m.dt, 0.5 * m.skin);
  try {
    e.run(3000);
    EXPECT_TRUE(finite_state(m));
    EXPECT_GT(m.cracks.size(), 0u);
  } catch (const Unstable& u) {
    EXPECT_NE(std::string(u.what()).find("stable timestep"), std::string::npos) << u.what();
    EXPECT_TRUE(finite_state(m));
  }
}

// A wall driven straight through an unconfined packing sweeps the discs ahead of it.
TEST(Extreme, WallDrivenThroughSpecimen) {
  Model m = packing(12, 1e-3, 1, 1, 1.0, 1e8, 0.5, 0.0, 9);
  m.params.sim.damping = DampingKind::kLocal;
  Wall w;
  w.ax = -1e-3;
  w.ay = 30e-3;
  w.bx = 30e-3;
  w.by = 30e-3;
  w.kn = w.ks = 1e8;
  w.vy = -5.0;
  w.group = m.walls.group("plate");
  m.walls.walls.push_back(w);
  Engine e(m);
  try {
    e.run(6000);
    ASSERT_TRUE(finite_state(m));
    // No disc is left behind the wall (above it) by more than its radius.
    const double yw = m.walls.walls[0].ay;
    for (size_t k = 0; k < m.p.size(); ++k) EXPECT_LT(m.p.y[k], yw + m.p.r[k]);
  } catch (const Unstable& u) {
    EXPECT_NE(std::string(u.what()).find("unstable at step"), std::string::npos);
    EXPECT_TRUE(finite_state(m));
  }
}

static Model bonded_block(double strength) {
  Model m = packing(10, 1e-3, 1, 1, 0.999, 1e8, 0.5, 0.0, 10);
  m.params.sim.damping = DampingKind::kLocal;
  add_box(m, 0, 0, 20e-3, 19.98e-3, 1e8, 0.5);
  m.walls.walls[2].vy = -0.5;
  { Engine e0(m); }
  for (size_t k = 0; k < m.contacts.size(); ++k) {
    const uint32_t i = m.contacts.i[k], j = m.contacts.j[k];
    if (std::hypot(m.p.x[j] - m.p.x[i], m.p.y[j] - m.p.y[i]) < m.p.r[i] + m.p.r[j])
      bond_pair(m, i, j, strength, strength);
  }
  return m;
}

TEST(Extreme, BondStrengthZeroBreaksEveryBondAtOnce) {
  Model m = bonded_block(0.0);
  ASSERT_GT(m.bonds.size(), 100u);
  Engine e(m);
  e.step();
  EXPECT_EQ(m.bonds.intact_count(), 0u);
  EXPECT_EQ(m.cracks.size(), m.bonds.size());
  e.run(500);
  EXPECT_TRUE(finite_state(m));
}

TEST(Extreme, BondStrengthHugeNeverBreaks) {
  Model m = bonded_block(1e12);
  Engine e(m);
  e.run(2000);
  EXPECT_TRUE(finite_state(m));
  EXPECT_EQ(m.cracks.size(), 0u);
  EXPECT_EQ(m.bonds.intact_count(), m.bonds.size());
}

// A user timestep far above the estimate is refused by the guard with a diagnosis.
TEST(Extreme, UserTimestepTooLargeStopsWithDiagnosis) {
  Model m = packing(10, 1e-3, 1, 1, 0.999, 1e11, 0.5, 1.0, 11);
  m.params.sim.dt_user = 1e-5;
  m.params.sim.guard_every = 5;
  Engine e(m);
  e.warned_dt = true;
  EXPECT_THROW(e.run(2000), Unstable);
  EXPECT_TRUE(finite_state(m));
}
