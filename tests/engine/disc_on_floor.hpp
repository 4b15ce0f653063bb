// rockcut tests: one disc (R = 1 mm, 2,700 kg/m^3) 0.1 mm above a frictionless floor of
// stiffness 1e9 N/m, moving down at v; the disc's k_n 1e9, k_s 4e8, no friction, so the
// contact is a linear spring of 5e8 N/m. Each test sets the damping and the timestep.
#pragma once
#include "engine/model.hpp"

namespace rockcut::test {

inline Model disc_above_floor(double v) {
  Model m;
  Material mat;
  mat.kn = 1e9;
  mat.ks = 4e8;
  mat.mu = 0.0;
  m.params.materials = {mat};
  m.p.add(0.0, 1.1e-3, 1e-3, 2700.0, 1.0, 0);
  m.p.vy[0] = -v;
  Wall w;
  w.ax = -0.01, w.ay = 0.0, w.bx = 0.01, w.by = 0.0, w.kn = w.ks = 1e9, w.mu = 0.0;
  w.group = m.walls.group("floor");
  m.walls.walls.push_back(w);
  return m;
}

}  // namespace rockcut::test
