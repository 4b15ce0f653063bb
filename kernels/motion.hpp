// rockcut kernels: centred-difference update of one degree of freedom.
#pragma once
#include <cmath>

namespace rockcut::kernels {

// PFC's local damping: the unbalanced force f is reduced by alpha |f| against the
// direction of the velocity v (v at the previous half step). (FLOPS: 3)
inline double local_damping(double f, double v, double alpha) {
  const double s = v > 0.0 ? 1.0 : (v < 0.0 ? -1.0 : 0.0);
  return f - alpha * std::fabs(f) * s;
}

// Velocity at t + dt/2 from the velocity at t - dt/2 (Newton, centred differences).
inline double advance_velocity(double v, double f, double inv_m, double dt) {
  return v + f * inv_m * dt;
}

}  // namespace rockcut::kernels
