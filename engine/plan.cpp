// rockcut: what the kernels read, derived from the pair list after it changes.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>

#include "engine/forces.hpp"
#include "engine/parallel.hpp"
#include "kernels/contact_laws.hpp"

namespace rockcut {

kernels::ParallelBondConsts parallel_bond_consts(const Model& m, const MaterialTable& mt,
                                                 uint32_t i, uint32_t j) {
  const uint16_t mi = m.p.mat[i], mj = m.p.mat[j];
  return kernels::parallel_bond_consts(mt.pb_lambda[mi], m.p.r[i], m.p.r[j], m.params.sim.thickness,
                                       std::min(mt.pb_kn[mi], mt.pb_kn[mj]),
                                       std::min(mt.pb_ks[mi], mt.pb_ks[mj]));
}

namespace {

// Per-pair stiffness and friction (more than one material), dashpots (viscous).
void law_constants(const Model& m, const StepPlan& plan, const MaterialTable& mt, Scratch& s) {
  const ContactList& c = m.contacts;
  const size_t n = c.size();
  PairConstants& L = s.law;
  const bool many = mt.count > 1;
  L.kn.resize(many ? n : 0);
  L.ks.resize(many ? n : 0);
  L.mu.resize(many ? n : 0);
  L.cn.resize(plan.viscous ? n : 0);
  L.cs.resize(plan.viscous ? n : 0);
  const double beta = m.params.sim.viscous_beta;
  const bool threads = n > size_t(4 * kParallelMinDiscs);  // independent entries: any order
#pragma omp parallel for schedule(static) if (threads)
  for (size_t k = 0; k < n; ++k) {
    const size_t pm = mt.pair(m.p.mat[c.i[k]], m.p.mat[c.j[k]]);
    if (many) {
      L.kn[k] = mt.kn_pair[pm];
      L.ks[k] = mt.ks_pair[pm];
      L.mu[k] = mt.mu_pair[pm];
    }
    if (plan.viscous) {
      const double meff = 1.0 / (m.p.inv_m[c.i[k]] + m.p.inv_m[c.j[k]]);
      L.cn[k] = 2.0 * beta * std::sqrt(meff * mt.kn_pair[pm]);
      L.cs[k] = 2.0 * beta * std::sqrt(meff * mt.ks_pair[pm]);
    }
  }
  // The bond list: strengths, and the parallel bonds' geometry and stiffness products.
  const size_t nb = c.bonded;
  L.tn.resize(nb);
  L.ts.resize(nb);
  const bool pb = plan.bonds == BondModel::kParallel;
  for (auto* v : {&L.rbar, &L.area, &L.inertia, &L.kn_area, &L.ks_area, &L.kn_inertia})
    v->resize(pb ? nb : 0);
  const double dead = std::numeric_limits<double>::quiet_NaN();
#pragma omp parallel for schedule(static) if (threads)
  for (size_t k = 0; k < nb; ++k) {
    // A bond broken since the last rebuild: NaN strengths make its lane unbonded.
    const bool intact = m.bonds.intact[c.bond[k]];
    L.tn[k] = intact ? m.bonds.tn[c.bond[k]] : dead;
    L.ts[k] = intact ? m.bonds.ts[c.bond[k]] : dead;
    if (!pb) continue;
    const kernels::ParallelBondConsts b = parallel_bond_consts(m, mt, c.i[k], c.j[k]);
    L.rbar[k] = b.rbar;
    L.area[k] = b.area;
    L.inertia[k] = b.inertia;
    L.kn_area[k] = b.kn_area;
    L.ks_area[k] = b.ks_area;
    L.kn_inertia[k] = b.kn_inertia;
  }
}

// Sorts key[a, b) (partner id << 32 | end; runs are a few pairs long: insertion sort). A
// disc's partners are distinct discs, so the ids never tie and the end bits never decide.
void sort_run(uint64_t* key, uint32_t a, uint32_t b) {
  for (uint32_t u = a + 1; u < b; ++u) {
    const uint64_t x = key[u];
    uint32_t v = u;
    for (; v > a && key[v - 1] > x; --v) key[v] = key[v - 1];
    key[v] = x;
  }
}

// The disc pass's copy of the plan (GatherPlan::offsets): offsets in doubles, four discs
// (a block of the disc pass) interleaved, entry 4 t + l of a block being end t of its disc
// l. Each block's runs are padded with the pad end 2 np to the longest of them, rounded
// up to even: the pass then sums a block in one loop of four independent chains, where it
// ran four loops a block, each to its own disc's length.
void offset_plan(GatherPlan& g, size_t n, size_t np) {
  constexpr size_t kDoublesPerEnd = sizeof(simd::EndForce) / sizeof(double);
  if ((2 * np + 1) * kDoublesPerEnd > UINT32_MAX)
    throw std::runtime_error("the gather plan: " + std::to_string(np) +
                             " pairs are more than its 32-bit offsets reach (about 5e8)");
  const size_t blocks = (n + 3) / 4;
  g.offset_start.resize(blocks + 1);
  g.offset_start[0] = 0;
  size_t total = 0;
  for (size_t b = 0; b < blocks; ++b) {
    uint32_t longest = 0;
    for (size_t q = 4 * b; q < std::min(n, 4 * b + 4); ++q)
      longest = std::max(longest, g.start[q + 1] - g.start[q]);
    total += 4 * size_t(longest + (longest & 1));
    if (total > UINT32_MAX)
      throw std::runtime_error("the gather plan: more than 2^32 entries for " + std::to_string(n) +
                               " discs");
    g.offset_start[b + 1] = uint32_t(total);
  }
  g.offsets.assign(total, uint32_t(2 * np * kDoublesPerEnd));
  for (size_t q = 0; q < n; ++q) {
    uint32_t o = g.offset_start[q / 4] + uint32_t(q % 4);
    for (uint32_t a = g.start[q]; a < g.start[q + 1]; ++a, o += 4)
      g.offsets[o] = uint32_t(g.adj[a] * kDoublesPerEnd);
  }
}

// The gather plan: each disc's ends where it is j, then those where it is i, each run
// in ascending partner id. Every pair of the list takes part (as in 12f891a's CSR),
// touching or not, so that the sums repeat its order exactly.
void gather_plan(const Model& m, Scratch& s) {
  const ContactList& c = m.contacts;
  const size_t n = m.p.size(), np = c.size();
  GatherPlan& g = s.plan;
  std::vector<uint32_t> as_j(n + 1, 0), as_i(n + 1, 0);
  for (size_t k = 0; k < np; ++k) {
    ++as_j[c.j[k] + 1];
    ++as_i[c.i[k] + 1];
  }
  g.start.assign(n + 1, 0);
  std::vector<uint32_t> mid(n);
  for (size_t q = 0; q < n; ++q) {
    mid[q] = g.start[q] + as_j[q + 1];
    g.start[q + 1] = mid[q] + as_i[q + 1];
  }
  // Each slot takes its end with the partner's id above it (end 2k is on i, partner j;
  // 2k + 1 on j, partner i), so that the sort compares plain integers.
  g.adj.resize(2 * np);
  std::vector<uint64_t>& key = s.plan_keys;
  key.resize(2 * np);
  const std::vector<uint32_t>& id = m.p.id;
  std::vector<uint32_t> fill_j(g.start.begin(), g.start.end() - 1), fill_i(mid);
  for (size_t k = 0; k < np; ++k) {
    key[fill_j[c.j[k]]++] = uint64_t(id[c.i[k]]) << 32 | uint32_t(2 * k + 1);
    key[fill_i[c.i[k]]++] = uint64_t(id[c.j[k]]) << 32 | uint32_t(2 * k);
  }
#pragma omp parallel for schedule(static) if (n > size_t(kParallelMinDiscs))
  for (size_t q = 0; q < n; ++q) {
    sort_run(key.data(), g.start[q], mid[q]);
    sort_run(key.data(), mid[q], g.start[q + 1]);
    for (uint32_t a = g.start[q]; a < g.start[q + 1]; ++a) g.adj[a] = uint32_t(key[a]);
  }
  offset_plan(g, n, np);
}

// The pairs' record offsets in the packed discs (simd::PairArrays::i, j).
void record_offsets(const ContactList& c, size_t discs, Scratch& s) {
  constexpr uint32_t w = simd::kDoublesPerRecord;
  if (discs > UINT32_MAX / w)
    throw std::length_error(std::to_string(discs) + " discs: more than the " +
                            std::to_string(UINT32_MAX / w) + " the pair kernels can address");
  const size_t np = c.size();
  s.hot_i.resize(np);
  s.hot_j.resize(np);
  for (size_t k = 0; k < np; ++k) s.hot_i[k] = c.i[k] * w, s.hot_j[k] = c.j[k] * w;
}

}  // namespace

void plan_pairs(const Model& m, const StepPlan& plan, const MaterialTable& mt, Scratch& s) {
  law_constants(m, plan, mt, s);
  gather_plan(m, s);
  s.broke.assign(m.contacts.bonded, 0);
  const size_t n = m.p.size(), np = m.contacts.size();
  record_offsets(m.contacts, n, s);
  if (s.wfx.size() != n) {
    s.wfx.assign(n, 0.0);
    s.wfy.assign(n, 0.0);
    s.wt.assign(n, 0.0);
  }
  s.e_friction.resize(plan.energy ? np : 0);
  s.e_viscous.resize(plan.energy && plan.viscous ? np : 0);
  s.e_damping.resize(plan.energy ? n : 0);
  s.e_body.resize(plan.energy && plan.gravity ? n : 0);
}

simd::DiscSource disc_source(const Model& m) {
  const ParticleState& p = m.p;
  return {p.x.data(), p.y.data(), p.theta.data(), p.r.data(), p.vx.data(), p.vy.data(), p.w.data()};
}

simd::PairArrays pair_arrays(Model& m, Scratch& s) {
  ContactList& c = m.contacts;
  // The pairs' ends, then the gather's pad (GatherPlan), which no kernel writes.
  s.ends.resize(2 * c.size() + 1);
  s.ends.back() = simd::EndForce{-0.0, -0.0, -0.0, -0.0};
  return {s.hot_i.data(), s.hot_j.data(), c.fn.data(),    c.fs.data(),
          c.pb_fn.data(), c.pb_fs.data(), c.pb_m.data(),  c.fx.data(),
          c.fy.data(),    s.ends.data(),  c.state.data(), s.broke.data()};
}

simd::PairLaw pair_law(const Model& m, const MaterialTable& mt, const Scratch& s) {
  simd::PairLaw law;
  const PairConstants& L = s.law;
  if (mt.count == 1) {
    law.kn = mt.kn_pair[0];
    law.ks = mt.ks_pair[0];
    law.mu = mt.mu_pair[0];
  } else {
    law.kn_k = L.kn.data();
    law.ks_k = L.ks.data();
    law.mu_k = L.mu.data();
  }
  law.cn = L.cn.data();
  law.cs = L.cs.data();
  law.tn = L.tn.data();
  law.ts = L.ts.data();
  law.rbar = L.rbar.data();
  law.area = L.area.data();
  law.inertia = L.inertia.data();
  law.kn_area = L.kn_area.data();
  law.ks_area = L.ks_area.data();
  law.kn_inertia = L.kn_inertia.data();
  law.dt = m.dt;
  return law;
}

}  // namespace rockcut
