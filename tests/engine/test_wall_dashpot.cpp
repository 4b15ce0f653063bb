// rockcut: viscous damping acts on disc-wall contacts as on disc-disc ones (issue 20,
// "smaller defects": it acted between discs only, so a disc bounced off a wall
// elastically). A disc dropped on a wall rebounds with the restitution of a linear spring
// and dashpot of damping ratio beta, e = exp(-pi beta / sqrt(1 - beta^2)), and the
// dashpot's work is booked as viscous dissipation.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/energy.hpp"
#include "engine/engine.hpp"
#include "tests/engine/disc_on_floor.hpp"

using namespace rockcut;

namespace {

// The disc 0.1 mm above the floor, moving down at v.
Model drop(double beta, double v) {
  Model m = test::disc_above_floor(v);
  m.params.sim.damping = DampingKind::kViscous;
  m.params.sim.viscous_beta = beta;
  m.params.sim.energy = true;
  m.params.sim.dt_safety = 0.02;  // ~150 steps in contact: the scheme's error is small
  return m;
}

}  // namespace

TEST(WallDashpot, RestitutionOfADiscOnAWall) {
  for (double beta : {0.1, 0.3}) {
    Model m = drop(beta, 1.0);
    Engine e(m);
    e.run(20000);  // the disc is well clear of the wall by then
    ASSERT_GT(m.p.y[0], 1.0e-3) << "the disc did not leave the wall";
    const double e_measured = m.p.vy[0] / 1.0;
    const double e_exact = std::exp(-M_PI * beta / std::sqrt(1.0 - beta * beta));
    EXPECT_NEAR(e_measured, e_exact, 0.02 * e_exact) << "beta " << beta;
    // The kinetic energy lost went into the dashpot.
    const double lost = 0.5 * m.p.m[0] * (1.0 - m.p.vy[0] * m.p.vy[0]);
    EXPECT_NEAR(m.energy.viscous, lost, 0.01 * lost) << "beta " << beta;
  }
}
