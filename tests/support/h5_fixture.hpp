// rockcut: a hand-built Model with random contents in every field, for I/O round trips;
// random but consistent (pairs sorted with i < j, bonds on pairs, the adjacency of the
// pairs, indices in range), so that the checkpoint's check_model accepts it.
#pragma once
#include <algorithm>
#include <cmath>
#include <random>
#include <set>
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
    mat.tn_mean = std::abs(u(g));
    mat.pb_ks = std::abs(u(g));
    mat.pb_ts_std = std::abs(u(g));
    m.params.materials.push_back(mat);
  }
  ParticleState& p = m.p;
  for (auto* v : {&p.x, &p.y, &p.vx, &p.vy, &p.w, &p.theta, &p.fx, &p.fy, &p.t, &p.r, &p.inv_m,
                  &p.inv_i, &p.m, &p.inertia, &p.x0, &p.y0})
    fill(*v, n);
  for (auto& r : p.r) r = 0.001 + std::abs(r) * 0.002;
  for (auto* v : {&p.inv_m, &p.inv_i, &p.m, &p.inertia})
    for (double& x : *v) x = std::abs(x);
  p.mat.resize(n);
  p.fix.resize(n);
  p.id.resize(n);
  for (size_t k = 0; k < n; ++k) {
    p.mat[k] = static_cast<uint16_t>(g() % 2);
    p.fix[k] = static_cast<uint8_t>(g() % 8);
    p.id[k] = static_cast<uint32_t>(k * 3 + 1);
  }
  // Distinct random pairs i < j: the bonds' first, then more, sorted into the pair list.
  auto pair_key = [](uint32_t i, uint32_t j) { return (uint64_t(i) << 32) | j; };
  std::set<uint64_t> pairs;
  std::vector<uint64_t> bonded;
  const size_t ncont = std::max(2 * n, nb);
  while (pairs.size() < ncont) {
    uint32_t i = static_cast<uint32_t>(g() % n), j = static_cast<uint32_t>(g() % n);
    if (i == j) continue;
    if (i > j) std::swap(i, j);
    if (pairs.insert(pair_key(i, j)).second && bonded.size() < nb) bonded.push_back(pair_key(i, j));
  }
  BondState& b = m.bonds;
  b.model = BondModel::kParallel;
  for (size_t k = 0; k < nb; ++k) {
    b.i.push_back(static_cast<uint32_t>(bonded[k] >> 32));
    b.j.push_back(static_cast<uint32_t>(bonded[k] & 0xffffffffu));
    b.intact.push_back(static_cast<uint8_t>(k % 3 != 0));
    b.break_step.push_back(k % 3 != 0 ? -1 : static_cast<int64_t>(10 * k));
  }
  fill(b.tn, nb);
  fill(b.ts, nb);
  for (double& x : b.tn) x = std::abs(x);
  for (double& x : b.ts) x = std::abs(x);
  fill(b.pb_fn, nb);
  fill(b.pb_fs, nb);
  fill(b.pb_m, nb);
  ContactList& c = m.contacts;
  const std::vector<uint64_t> sorted(pairs.begin(), pairs.end());
  for (uint64_t key : sorted) {
    c.i.push_back(static_cast<uint32_t>(key >> 32));
    c.j.push_back(static_cast<uint32_t>(key & 0xffffffffu));
    c.bond.push_back(-1);
  }
  for (size_t k = 0; k < nb; ++k)
    c.bond[std::lower_bound(sorted.begin(), sorted.end(), bonded[k]) - sorted.begin()] =
        static_cast<int32_t>(k);
  for (auto* v : {&c.fn, &c.fs, &c.fx, &c.fy, &c.ti, &c.tj, &c.kn}) fill(*v, ncont);
  for (double& x : c.kn) x = std::abs(x);
  // The CSR adjacency of the pairs, as the engine builds it.
  c.adj_start.assign(n + 1, 0);
  for (size_t k = 0; k < ncont; ++k) ++c.adj_start[c.i[k] + 1], ++c.adj_start[c.j[k] + 1];
  for (size_t q = 0; q < n; ++q) c.adj_start[q + 1] += c.adj_start[q];
  c.adj_idx.resize(2 * ncont);
  c.adj_sign.resize(2 * ncont);
  std::vector<uint32_t> at(c.adj_start.begin(), c.adj_start.end() - 1);
  for (size_t k = 0; k < ncont; ++k) {
    const uint32_t a = at[c.i[k]]++, q = at[c.j[k]]++;
    c.adj_idx[a] = c.adj_idx[q] = static_cast<uint32_t>(k);
    c.adj_sign[a] = -1;
    c.adj_sign[q] = 1;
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
  std::set<uint64_t> near;  // disc-wall pairs, sorted by (disc, wall)
  while (near.size() < std::min(n / 2, n * nw))
    near.insert(pair_key(static_cast<uint32_t>(g() % n), static_cast<uint32_t>(g() % nw)));
  for (uint64_t key : near) {
    m.wall_contacts.p.push_back(static_cast<uint32_t>(key >> 32));
    m.wall_contacts.w.push_back(static_cast<uint32_t>(key & 0xffffffffu));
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
