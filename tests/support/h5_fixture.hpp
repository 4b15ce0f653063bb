// rockcut: a hand-built Model with random contents in every field, for I/O round trips.
#pragma once
#include <random>
#include <string>
#include <type_traits>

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
  // Every array of a container, from its field list: random bits of the right type.
  auto fill_all = [&](auto& container, size_t k) {
    container.for_each_field([&](const char*, auto& v) {
      v.resize(k);
      for (auto& x : v) x = static_cast<std::decay_t<decltype(x)>>(u(g) * 1000.0);
    });
  };
  ParticleState& p = m.p;
  fill_all(p, n);
  for (auto& r : p.r) r = 0.001 + std::abs(u(g)) * 0.002;
  for (size_t k = 0; k < n; ++k) {
    p.mat[k] = static_cast<uint16_t>(g() % 2);
    p.fix[k] = static_cast<uint8_t>(g() % 8);
    p.id[k] = static_cast<uint32_t>(k * 3 + 1);
  }
  BondState& b = m.bonds;
  b.model = BondModel::kParallel;
  fill_all(b, nb);
  for (size_t k = 0; k < nb; ++k) {
    b.i[k] = static_cast<uint32_t>(g() % n);
    b.j[k] = static_cast<uint32_t>(g() % n);
    b.intact[k] = static_cast<uint8_t>(k % 3 != 0);
    b.break_step[k] = k % 3 != 0 ? -1 : static_cast<int64_t>(10 * k);
  }
  ContactList& c = m.contacts;
  const size_t ncont = 2 * n;
  fill_all(c, ncont);
  for (size_t k = 0; k < ncont; ++k) {
    c.i[k] = static_cast<uint32_t>(g() % n);
    c.j[k] = static_cast<uint32_t>(g() % n);
    c.bond[k] = static_cast<int32_t>(g() % nb) - 1;
    c.state[k] = static_cast<uint8_t>(g() % 4);
  }
  c.bonded = ncont / 3;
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
  fill_all(m.wall_contacts, n / 2);
  for (size_t k = 0; k < n / 2; ++k) {
    m.wall_contacts.p[k] = static_cast<uint32_t>(g() % n);
    m.wall_contacts.w[k] = static_cast<uint32_t>(g() % nw);
  }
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
  m.energy = {u(g), u(g), u(g), u(g), u(g), u(g)};
  m.params.sim.energy = true;
  m.rng.seed(seed * 7 + 1);
  for (int k = 0; k < 17; ++k) m.rng();  // a state that is not the seed's
  return m;
}

}  // namespace rockcut::fixture
