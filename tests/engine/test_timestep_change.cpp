// rockcut: a timestep re-estimated inside a contact keeps the centred-difference scheme
// second order (issue 20, "smaller defects"). Velocities live at half steps, so the kick
// between two of them spans the mean of the steps on either side of the force; with the
// new step alone the kick was short (or long) by half the change, a first-order error in
// the energy at every re-estimate, so restitution did not converge with dt_safety.
//
// An undamped, frictionless disc hits a wall (a linear spring of series stiffness k):
// it leaves with the speed it came in with. The step is cut to a quarter part-way into
// the contact, while the disc still closes fast and the force is large.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "engine/engine.hpp"
#include "tests/engine/disc_on_floor.hpp"

using namespace rockcut;

namespace {

constexpr double kV = 1.0;  // impact speed [m/s]

Model drop() {
  Model m = test::disc_above_floor(kV);
  m.params.sim.damping = DampingKind::kNone;
  m.params.sim.dt_every = 1;  // the step is read from dt_user every step
  return m;
}

// Rebound speed over impact speed, the step cut from dt to dt / 4 once the overlap
// passes `at` of its peak (never, for at > 1).
double restitution(double steps_in_contact, double at) {
  Model m = drop();
  const double k = 0.5e9, mass = m.p.m[0], omega = std::sqrt(k / mass);
  const double dt = M_PI / omega / steps_in_contact, peak = kV / omega;
  m.params.sim.dt_user = dt;
  Engine e(m);
  for (int s = 0; s < 100000 && (m.p.vy[0] < 0.0 || m.p.y[0] < 1.0e-3); ++s) {
    const double overlap = 1.0e-3 - m.p.y[0];
    if (overlap > at * peak) m.params.sim.dt_user = 0.25 * dt;
    e.run(1);
  }
  return m.p.vy[0] / kV;
}

}  // namespace

// The reference: a constant step, the scheme's own error at 40 steps a contact.
TEST(TimestepChange, ConstantStepRestitution) { EXPECT_NEAR(restitution(40.0, 2.0), 1.0, 2e-3); }

// Cut to a quarter at 30-90 % of the peak overlap: with the new step's kick the rebound
// was off by 1.0-1.5 % of the speed; with the mean of the two, the error stays at the
// constant step's size.
TEST(TimestepChange, StepCutInsideAContact) {
  for (double at : {0.3, 0.5, 0.7, 0.9}) {
    const double e = restitution(40.0, at);
    EXPECT_NEAR(e, 1.0, 2e-3) << "step cut at " << at << " of the peak overlap";
  }
}

// Second order: the error stays below (omega dt)^2 / 2 at every step size (with the new
// step's kick it was first order, about 0.18 omega dt: 2.8e-2 at 20 steps a contact,
// 3.7e-3 at 160, where the bound is 1.2e-2 and 1.9e-4).
TEST(TimestepChange, ErrorIsSecondOrderInTheStep) {
  for (double n : {20.0, 40.0, 80.0, 160.0}) {
    const double err = std::fabs(restitution(n, 0.7) - 1.0), wdt = M_PI / n;
    std::printf("%g steps a contact: |e - 1| = %.3e (constant step %.3e)\n", n, err,
                std::fabs(restitution(n, 2.0) - 1.0));
    EXPECT_LT(err, 0.5 * wdt * wdt) << n << " steps a contact";
  }
}
