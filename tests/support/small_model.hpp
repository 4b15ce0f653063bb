// rockcut: a small Model that check_model accepts, for the checkpoint tests and fuzzer:
// three discs, two pairs (one bonded), a wall with one disc near it, one crack, so that
// every section holds something. Header-only (the fuzzer links no test library).
#pragma once
#include "engine/model.hpp"

namespace rockcut::test {

inline Model small_model() {
  Model m;
  m.params.materials.resize(1);
  m.params.materials[0].bond = BondModel::kContact;
  for (int k = 0; k < 3; ++k) {
    const size_t q = m.p.add(0.002 * k, 0.0, 0.001, 2700.0, 1.0, 0);
    m.p.vx[q] = 0.01 * k;
  }
  m.contacts.resize(2);
  m.contacts.i = {0, 1};
  m.contacts.j = {1, 2};
  m.contacts.bond = {0, -1};
  m.contacts.fn = {1.5, 0.0};
  m.bonds.i = {0};
  m.bonds.j = {1};
  m.bonds.tn = {1e4};
  m.bonds.ts = {2e4};
  m.bonds.intact = {1};
  m.bonds.break_step = {-1};
  m.bonds.model = BondModel::kContact;
  m.contacts.bonded = 1;  // pair 0 is the bond list
  Wall w;
  w.ax = -0.01, w.ay = -0.001, w.bx = 0.01, w.by = -0.001, w.kn = w.ks = 1e9;
  w.group = m.walls.group("floor");
  m.walls.walls.push_back(w);
  m.wall_contacts.p = {0};
  m.wall_contacts.w = {0};
  m.wall_contacts.fn = {0.5};
  m.wall_contacts.fs = {0.0};
  CrackEvent c{1, 1e-7, 0.001, 0.0, 1.57, 0.002, CrackType::kTensile, 1, 2, 1e-6, 0.0};
  m.cracks.push_back(c);
  m.step = 2;
  m.time = 2e-7;
  m.dt = 1e-7;
  m.dt_critical = 1.2e-7;
  m.x_ref = m.p.x;
  m.y_ref = m.p.y;
  m.skin = 2e-4;
  m.need_rebuild = false;
  return m;
}

}  // namespace rockcut::test
