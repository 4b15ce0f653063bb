// rockcut: a hand-built Model with random contents in every field, for I/O round trips.
// Random but consistent (unique sorted pairs, every intact bond listed, indices in range,
// positive radii and masses), so that the checkpoint's check_model accepts it.
#pragma once
#include <algorithm>
#include <random>
#include <set>
#include <string>
#include <type_traits>

#include "engine/model.hpp"
#include "engine/neighbor.hpp"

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
  // Every array of a container, from its field list: random bits of the right type.
  auto fill_all = [&](auto& container, size_t k) {
    container.for_each_field([&](const char*, auto& v) {
      v.resize(k);
      for (auto& x : v) {
        using T = std::decay_t<decltype(x)>;
        const double d = u(g) * 1000.0;
        // A negative double cast to an unsigned type is undefined; through int64_t it wraps.
        if constexpr (std::is_integral_v<T>)
          x = static_cast<T>(static_cast<int64_t>(d));
        else
          x = static_cast<T>(d);
      }
    });
  };
  ParticleState& p = m.p;
  fill_all(p, n);
  for (auto& r : p.r) r = 0.001 + std::abs(u(g)) * 0.002;
  for (auto* v : {&p.inv_m, &p.inv_i, &p.m, &p.inertia})
    for (double& x : *v) x = std::abs(x);
  for (size_t k = 0; k < n; ++k) {
    p.mat[k] = static_cast<uint16_t>(g() % 2);
    p.fix[k] = static_cast<uint8_t>(g() % 8);
    p.id[k] = static_cast<uint32_t>(k * 3 + 1);
  }
  // Ids ascend with the index, so a pair (i, j) with i < j has i of the lower id.
  const auto random_pairs = [&](size_t count, std::set<uint64_t> taken) {
    std::set<uint64_t> out;
    while (out.size() < count) {
      uint32_t a = static_cast<uint32_t>(g() % n), z = static_cast<uint32_t>(g() % n);
      if (a == z) continue;
      const uint64_t key = pair_key(std::min(a, z), std::max(a, z));
      if (!taken.count(key)) out.insert(key);
    }
    return out;
  };
  BondState& b = m.bonds;
  b.model = BondModel::kParallel;
  fill_all(b, nb);
  const std::set<uint64_t> bonded = random_pairs(nb, {});
  std::vector<uint64_t> bond_keys(bonded.begin(), bonded.end());
  std::shuffle(bond_keys.begin(), bond_keys.end(), g);  // bonds in any order
  for (size_t k = 0; k < nb; ++k) {
    b.i[k] = static_cast<uint32_t>(bond_keys[k] >> 32);
    b.j[k] = static_cast<uint32_t>(bond_keys[k] & 0xffffffffu);
    b.tn[k] = std::abs(b.tn[k]);
    b.ts[k] = std::abs(b.ts[k]);
    b.intact[k] = static_cast<uint8_t>(k % 3 != 0);
    b.break_step[k] = k % 3 != 0 ? -1 : static_cast<int64_t>(10 * k);
  }
  // The bond list: the intact bonds, sorted; then the unbonded pairs (broken bonds among
  // them), sorted.
  std::vector<std::pair<uint64_t, int32_t>> bond_list, rest;
  for (size_t k = 0; k < nb; ++k)
    (b.intact[k] ? bond_list : rest).push_back({bond_keys[k], static_cast<int32_t>(k)});
  for (uint64_t key : random_pairs(n, bonded)) rest.push_back({key, -1});
  std::sort(bond_list.begin(), bond_list.end());
  std::sort(rest.begin(), rest.end());
  ContactList& c = m.contacts;
  fill_all(c, bond_list.size() + rest.size());
  c.bonded = bond_list.size();
  size_t at = 0;
  for (const auto* list : {&bond_list, &rest})
    for (const auto& [key, bond] : *list) {
      c.i[at] = static_cast<uint32_t>(key >> 32);
      c.j[at] = static_cast<uint32_t>(key & 0xffffffffu);
      c.bond[at] = bond;
      c.state[at] = static_cast<uint8_t>(g() % 4);
      ++at;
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
  fill_all(m.wall_contacts, near.size());
  size_t w_at = 0;
  for (uint64_t key : near) {
    m.wall_contacts.p[w_at] = static_cast<uint32_t>(key >> 32);
    m.wall_contacts.w[w_at++] = static_cast<uint32_t>(key & 0xffffffffu);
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
