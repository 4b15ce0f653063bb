// rockcut: a hand-built Model with random contents in every field, for I/O round trips.
#pragma once
#include <random>
#include <string>

#include "engine/model.hpp"

namespace rockcut::fixture {

inline Model random_model(uint64_t seed, size_t n = 50, size_t nb = 80, size_t nw = 3,
                          size_t nc = 7) {
  std::mt19937_64 g(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  auto fill = [&](std::vector<double>& v, size_t k) {
    v.resize(k);
    for (auto& x : v) x = u(g);
  };
  Model m;
  m.params.sim.thickness = 0.5 + u(g) * 0.1;
  m.params.sim.damping = DampingKind::kViscous;
  m.params.sim.viscous_beta = 0.05;
  m.params.sim.gy = -9.81;
  m.params.sim.dt_user = 1e-7;
  m.params.sim.threads = 3;
  for (int k = 0; k < 2; ++k) {
    Material mat;
    mat.name = "mat" + std::to_string(k);
    mat.density = 2000 + 100 * u(g);
    mat.bond = k ? BondModel::kParallel : BondModel::kContact;
    mat.tn_mean = u(g);
    mat.pb_ks = u(g);
    mat.pb_ts_std = u(g);
    m.params.materials.push_back(mat);
  }
  ParticleState& p = m.p;
  for (auto* v : {&p.x, &p.y, &p.vx, &p.vy, &p.w, &p.theta, &p.fx, &p.fy, &p.t, &p.r, &p.inv_m,
                  &p.inv_i, &p.m, &p.inertia, &p.x0, &p.y0})
    fill(*v, n);
  for (auto& r : p.r) r = 0.001 + std::abs(r) * 0.002;
  p.mat.resize(n);
  p.fix.resize(n);
  p.id.resize(n);
  for (size_t k = 0; k < n; ++k) {
    p.mat[k] = static_cast<uint16_t>(g() % 2);
    p.fix[k] = static_cast<uint8_t>(g() % 8);
    p.id[k] = static_cast<uint32_t>(k * 3 + 1);
  }
  BondState& b = m.bonds;
  b.model = BondModel::kParallel;
  for (size_t k = 0; k < nb; ++k) {
    b.i.push_back(static_cast<uint32_t>(g() % n));
    b.j.push_back(static_cast<uint32_t>(g() % n));
    b.intact.push_back(static_cast<uint8_t>(k % 3 != 0));
    b.break_step.push_back(k % 3 != 0 ? -1 : static_cast<int64_t>(10 * k));
  }
  fill(b.tn, nb);
  fill(b.ts, nb);
  fill(b.pb_fn, nb);
  fill(b.pb_fs, nb);
  fill(b.pb_m, nb);
  ContactList& c = m.contacts;
  size_t ncont = 2 * n;
  for (size_t k = 0; k < ncont; ++k) {
    c.i.push_back(static_cast<uint32_t>(g() % n));
    c.j.push_back(static_cast<uint32_t>(g() % n));
    c.bond.push_back(static_cast<int32_t>(g() % nb) - 1);
  }
  for (auto* v : {&c.fn, &c.fs, &c.fx, &c.fy, &c.ti, &c.tj, &c.kn}) fill(*v, ncont);
  for (size_t k = 0; k <= n; ++k) c.adj_start.push_back(static_cast<uint32_t>(2 * k));
  for (size_t k = 0; k < 2 * n; ++k) {
    c.adj_idx.push_back(static_cast<uint32_t>(g() % ncont));
    c.adj_sign.push_back(k % 2 ? 1 : -1);
  }
  m.walls.group_names = {"pick", "boundary"};
  for (size_t k = 0; k < nw; ++k) {
    Wall w;
    w.shape = k % 2 ? WallShape::kArc : WallShape::kSegment;
    w.ax = u(g);
    w.ay = u(g);
    w.bx = u(g);
    w.by = u(g);
    w.cx = u(g);
    w.cy = u(g);
    w.rho = std::abs(u(g));
    w.a0 = u(g);
    w.a1 = u(g);
    w.vx = u(g);
    w.vy = u(g);
    w.omega = u(g);
    w.px = u(g);
    w.py = u(g);
    w.kn = 1e9;
    w.ks = 4e8;
    w.mu = 0.3;
    w.group = static_cast<int>(k % 2);
    m.walls.walls.push_back(w);
  }
  for (auto* v : {&m.walls.group_fx, &m.walls.group_fy, &m.walls.group_m, &m.walls.group_refx,
                  &m.walls.group_refy})
    fill(*v, 2);
  for (size_t k = 0; k < n / 2; ++k) {
    m.wall_contacts.p.push_back(static_cast<uint32_t>(g() % n));
    m.wall_contacts.w.push_back(static_cast<uint32_t>(g() % nw));
  }
  fill(m.wall_contacts.fn, n / 2);
  fill(m.wall_contacts.fs, n / 2);
  for (size_t k = 0; k < nc; ++k)
    m.cracks.push_back(CrackEvent{static_cast<int64_t>(100 * k), 1e-6 * k, u(g), u(g), u(g), u(g),
                                  k % 2 ? CrackType::kShear : CrackType::kTensile,
                                  static_cast<uint32_t>(k), static_cast<uint32_t>(k + 1), u(g),
                                  u(g)});
  m.step = 123456789;
  m.time = 0.0123;
  m.dt = 1.5e-8;
  m.dt_critical = 2.1e-8;
  fill(m.x_ref, n);
  fill(m.y_ref, n);
  m.wall_travel = 1e-5;
  m.skin = 2e-4;
  m.need_rebuild = false;
  m.rng.seed(seed * 7 + 1);
  for (int k = 0; k < 17; ++k) m.rng();  // a state that is not the seed's
  return m;
}

}  // namespace rockcut::fixture
