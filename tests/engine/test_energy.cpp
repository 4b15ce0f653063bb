// The energy ledger against analytical budgets: each dissipation term equals the energy a
// simple motion loses, and a bonded compression closes its balance (engine/energy.hpp).
#include <gtest/gtest.h>

#include <cmath>

#include "drivers/scene.hpp"
#include "drivers/scene_box.hpp"
#include "engine/energy.hpp"
#include "tests/support/engine_fixture.hpp"

using namespace rockcut;
using rockcut::test::make_model;

namespace {

// A disc sliding on a fixed frictional wall, not rolling: all its kinetic energy goes
// into friction, mu m g per metre.
TEST(Energy, SlidingDiscLosesItsKineticEnergyToFriction) {
  const double R = 1e-3, g = 9.81, mu = 0.4, v0 = 0.05;
  Model m = make_model(1e7, 1e7, mu);
  m.params.sim.energy = true;
  m.params.sim.gy = -g;
  const double mass = 2700 * M_PI * R * R, kn = 1e7 * 1e9 / (1e7 + 1e9);
  m.p.add(0, R - mass * g / kn, R, 2700, 1, 0);
  m.p.fix[0] = kFixRot;
  m.p.vx[0] = v0;
  Wall w;
  w.ax = -1;
  w.bx = 1;
  w.kn = w.ks = 1e9;
  w.mu = mu;
  w.group = m.walls.group("floor");
  m.walls.walls.push_back(w);
  Engine e(m);
  const StoredEnergy start = stored_energy(m);
  e.run(40000);
  const StoredEnergy now = stored_energy(m);
  const double ke0 = 0.5 * mass * v0 * v0;
  // Stopped, but for the undamped vibration left on the springs.
  ASSERT_LT(now.kinetic_translation, 1e-3 * ke0) << "the disc has not stopped";
  EXPECT_NEAR(m.energy.friction, ke0, 0.02 * ke0);
  EXPECT_NEAR(energy_balance_error(m.energy, start, now), 0.0, 0.02 * ke0);
}

// A falling disc with local damping: gravity's work m g h is the kinetic energy plus
// what damping took, and the ledger's body work is m g h.
TEST(Energy, GravityWorkIsKineticEnergyPlusDamping) {
  Model m = make_model();
  m.params.sim.energy = true;
  m.params.sim.damping = DampingKind::kLocal;
  m.params.sim.local_damping = 0.3;
  m.params.sim.gy = -9.81;
  m.params.sim.dt_user = 1e-5;
  m.p.add(0, 0, 1e-3, 2700, 1, 0);
  Engine e(m);
  const StoredEnergy start = stored_energy(m);
  e.run(5000);
  const StoredEnergy now = stored_energy(m);
  const double h = -m.p.y[0], mg = m.p.m[0] * 9.81;
  EXPECT_NEAR(m.energy.body_work, mg * h, 1e-3 * mg * h);
  EXPECT_GT(m.energy.local_damping, 0.1 * mg * h);
  EXPECT_NEAR(energy_balance_error(m.energy, start, now), 0.0, 1e-3 * mg * h);
}

// A head-on collision with contact dashpots: the kinetic energy lost is the viscous term.
TEST(Energy, ViscousCollisionLossIsTheDashpotsWork) {
  Model m = make_model(1e8, 1e8, 0.0);
  m.params.sim.energy = true;
  m.params.sim.damping = DampingKind::kViscous;
  m.params.sim.viscous_beta = 0.2;
  m.params.sim.dt_user = 2e-8;
  m.p.add(0, 0, 1e-3, 2700, 1, 0);
  m.p.add(2.0e-3 + 2e-6, 0, 1e-3, 2700, 1, 0);
  m.p.vx[0] = 1.0;
  m.p.vx[1] = -1.0;
  Engine e(m);
  const StoredEnergy start = stored_energy(m);
  e.run(20000);
  const StoredEnergy now = stored_energy(m);
  ASSERT_TRUE(m.contacts.size() == 0 || !m.contacts.active(0)) << "still in contact";
  ASSERT_LT(m.p.vx[0], 0.0) << "no rebound";
  const double lost = start.total() - now.total();
  EXPECT_GT(lost, 0.3 * start.total());
  EXPECT_NEAR(m.energy.viscous, lost, 0.01 * lost);
}

// An undamped, frictionless collision conserves energy to the scheme's accuracy.
TEST(Energy, ElasticCollisionBalancesToTheSchemesError) {
  Model m = make_model(1e8, 1e8, 0.0);
  m.params.sim.energy = true;
  m.params.sim.dt_user = 2e-9;
  m.p.add(0, 0, 1e-3, 2700, 1, 0);
  m.p.add(2.0e-3 + 2e-6, 0, 1e-3, 2700, 1, 0);
  m.p.vx[0] = 1.0;
  m.p.vx[1] = -1.0;
  Engine e(m);
  const StoredEnergy start = stored_energy(m);
  e.run(200000);
  const StoredEnergy now = stored_energy(m);
  EXPECT_NEAR(energy_balance_error(m.energy, start, now), 0.0, 1e-3 * start.total());
}

// A bonded box compressed by its top wall until bonds break: the walls' work is the
// stored energy plus what friction, damping and the breaks took. Measured: 104.5 J of
// work, 72.5 J stored, 23.9 J damped, 8.5 J in friction, 0.14 J released, error 0.04 %;
// the bound is 0.2 %, so that a damping term 1 % off fails it.
TEST(Energy, BondedCompressionClosesItsBalance) {
  register_builtin_scenes();
  Config cfg = load_config_text(
      "scene = \"box\"\n", "energy-box",
      {"box.width_mm=10", "box.height_mm=10", "box.relax_steps=200", "box.top_speed_m_s=2",
       "box.bond=contact", "box.tn_N=800", "box.ts_N=1600", "sim.dt_safety=0.2"});
  Model m = build_box_model(cfg);
  m.params.sim.energy = true;
  Engine e(m);
  const StoredEnergy start = stored_energy(m);
  e.run(6000);
  const StoredEnergy now = stored_energy(m);
  EXPECT_GT(m.cracks.size(), 20u);
  EXPECT_GT(m.energy.bond_break, 0.0);
  EXPECT_GT(m.energy.local_damping, 0.0);
  const double err = energy_balance_error(m.energy, start, now);
  EXPECT_LT(std::fabs(err), 2e-3 * m.energy.boundary_work)
      << "boundary work " << m.energy.boundary_work << " J, error " << err << " J";
}

// Accounting changes no bit of the motion.
TEST(Energy, AccountingChangesNoBit) {
  register_builtin_scenes();
  Config cfg = load_config_text("scene = \"box\"\n", "energy-bits",
                                {"box.width_mm=8", "box.height_mm=8", "box.relax_steps=100",
                                 "box.top_speed_m_s=2", "box.bond=parallel"});
  Model a = build_box_model(cfg), b = a;
  b.params.sim.energy = true;
  Engine ea(a), eb(b);
  ea.run(500);
  eb.run(500);
  EXPECT_EQ(state_hash(a), state_hash(b));
}

}  // namespace
