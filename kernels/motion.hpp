// rockcut kernels: centred-difference update of one degree of freedom.
#pragma once
#include <cmath>

#include "kernels/lanes.hpp"

namespace rockcut::kernels {

// PFC's local damping: the unbalanced force f is reduced by alpha |f| against the
// direction of the velocity v (v at the previous half step). (FLOPS: 3)
template <class T>
static inline __attribute__((always_inline)) T local_damping(T f, T v, double alpha) {
  const T s = select(v > T{}, T{} + 1.0, select(v < T{}, T{} - 1.0, T{}));
  return f - alpha * abs_of(f) * s;
}

// Velocity at t + dt/2 from the velocity at t - dt/2 (Newton, centred differences).
template <class T>
static inline __attribute__((always_inline)) T advance_velocity(T v, T f, T inv_m, double dt) {
  return v + f * inv_m * dt;
}

}  // namespace rockcut::kernels
