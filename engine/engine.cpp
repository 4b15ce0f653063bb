// rockcut: the time step, assembled from the stages a scene needs.
#include "engine/engine.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "engine/fields.hpp"
#include "engine/neighbor.hpp"
#include "engine/parallel.hpp"
#include "engine/validate.hpp"
#include "kernels/contact_laws.hpp"

namespace rockcut {

namespace {

// True when the bond list holds every intact bond and only bonds (a list edited by hand,
// or bonds installed since the last rebuild, is re-partitioned).
bool partitioned(const ContactList& c, const BondState& b) {
  for (size_t k = 0; k < c.size(); ++k)
    if (k < c.bonded ? c.bond[k] < 0 : holds_bond(c, b, k)) return false;
  return true;
}

}  // namespace

Engine::Engine(Model& m) : Engine(m, simd::kernels()) {}

Engine::Engine(Model& m, const simd::KernelSet& kernels) : m_(m), kernels_(kernels) {
  plan_ = plan_for(m_);
  mt_ = material_table(m_.params);
  if (m_.skin <= 0.0) {
    double rmax = 0.0;
    for (double r : m_.p.r) rmax = std::max(rmax, r);
    m_.skin = m_.params.sim.skin_fraction * rmax;
  }
  // A model restored from a checkpoint keeps its lists as they were, so that a resumed
  // run rebuilds (and re-estimates dt) at exactly the same steps.
  if (!partitioned(m_.contacts, m_.bonds)) partition_bonds(m_);
  [[maybe_unused]] const bool rebuilt = m_.need_rebuild;  // read by ROCKCUT_VALIDATE
  if (m_.need_rebuild) {
    rebuild_neighbours(m_, s_);
  } else if (!m_.walls.empty()) {
    link_wall_ends(m_.walls, s_);
  }
  plan_pairs(m_, plan_, mt_, s_);
#ifdef ROCKCUT_VALIDATE
  validate_lists(m_, s_, rebuilt);
#endif
  if (m_.dt <= 0.0) update_timestep();
  dt_last_ = m_.dt;
}

void Engine::update_timestep() {
  ++times_.dt_estimates;
  m_.dt_critical = estimate_critical_dt();
  const SimParams& sp = m_.params.sim;
  if (sp.dt_user > 0.0) {
    m_.dt = sp.dt_user;
    if (sp.dt_user > sp.dt_safety * m_.dt_critical && !warned_dt) {
      std::fprintf(stderr,
                   "rockcut: warning: timestep %.3e s is above %.2f x the critical estimate "
                   "%.3e s; the run may go unstable\n",
                   sp.dt_user, sp.dt_safety, m_.dt_critical);
      warned_dt = true;
    }
  } else {
    m_.dt = sp.dt_safety * m_.dt_critical;
  }
}

// The stiffness pair k counts in the estimate: what its last evaluation carried, or
// where it has not been evaluated since the rebuild, what its geometry says it will.
// A parallel bond's k_n A is the plan's for the bond list (law_constants: the same function
// of the same radii); a flag carried past a rebuild out of the list is computed afresh.
double Engine::pair_stiffness(size_t k, size_t pm) const {
  const ContactList& c = m_.contacts;
  const ParticleState& p = m_.p;
  const uint32_t i = c.i[k], j = c.j[k];
  const uint8_t st = c.state[k];
  if (st != kPairIdle) {
    double kk = (st & kPairTouching) ? mt_.kn_pair[pm] : 0.0;
    if (st & kPairBondStiff)
      kk += k < s_.law.kn_area.size() ? s_.law.kn_area[k]
                                      : parallel_bond_consts(m_, mt_, i, j).kn_area;
    return kk;
  }
  const double dx = p.x[j] - p.x[i], dy = p.y[j] - p.y[i], rs = p.r[i] + p.r[j];
  return holds_bond(c, m_.bonds, k) || dx * dx + dy * dy < rs * rs ? mt_.kn_pair[pm] : 0.0;
}

double Engine::estimate_critical_dt() {
  const ParticleState& p = m_.p;
  const ContactList& c = m_.contacts;
  const GatherPlan& g = s_.plan;
  const long n = static_cast<long>(p.size());
  std::vector<double>& wall_k = s_.ksum;  // reused: no allocation per estimate
  wall_k.assign(n, 0.0);
  // Every wall within the skin counts, touching or not: a wall may be far stiffer
  // than the discs, and a fast one reaches a disc between two estimates.
  double vwall = 0.0;
  for (size_t q = 0; q < m_.wall_contacts.size(); ++q) {
    const Wall& wl = m_.walls.walls[m_.wall_contacts.w[q]];
    wall_k[m_.wall_contacts.p[q]] += kernels::series(mt_.kn[p.mat[m_.wall_contacts.p[q]]], wl.kn);
  }
  for (const Wall& wl : m_.walls.walls) {
    const double reach = wl.shape == WallShape::kSegment
                             ? std::max(std::hypot(wl.ax - wl.px, wl.ay - wl.py),
                                        std::hypot(wl.bx - wl.px, wl.by - wl.py))
                             : std::hypot(wl.cx - wl.px, wl.cy - wl.py) + wl.rho;
    vwall = std::max(vwall, std::hypot(wl.vx, wl.vy) + std::fabs(wl.omega) * reach);
  }
  // A wall must not cross more than half the skin in one step (after the safety
  // factor), or it could pass discs that are not in its contact list yet.
  double dt = vwall > 0.0 ? 0.5 * m_.skin / vwall / m_.params.sim.dt_safety : 1e300;
  // Translation: sqrt(m / sum k_n); rotation: sqrt(I / (r^2 sum k_s)) (PFC's estimate).
  // A disc with no contact is rated by its own stiffness, so its first contact is safe.
  // The stiffness each pair counts (and its shear stiffness, 0 where it counts none), once
  // a pair; then each disc's sums over its pair ends in the gather's order. A pair that
  // counts nothing adds +0.0 to sums that start at +0.0 and only grow: the same bits as
  // skipping it, with no branch in the sum.
  const size_t np = c.size();
  std::vector<double>& kn_of = s_.pair_kn;
  std::vector<double>& ks_of = s_.pair_ks;
  kn_of.resize(np);
  ks_of.resize(np);
#pragma omp parallel for schedule(static) if (np > size_t(4 * kParallelMinDiscs))
  for (size_t k = 0; k < np; ++k) {
    const size_t pm = mt_.count == 1 ? 0 : mt_.pair(p.mat[c.i[k]], p.mat[c.j[k]]);
    const double kk = pair_stiffness(k, pm);
    kn_of[k] = kk <= 0.0 ? 0.0 : kk;  // (a NaN still counts, as it did when skipped by test)
    ks_of[k] = kk <= 0.0 ? 0.0 : mt_.ks_pair[pm];
  }
  // sqrt is monotone and correctly rounded, so the least of the square roots is the square
  // root of the least ratio: one sqrt for all discs, the same dt.
  double v2max = 0.0, trans = HUGE_VAL, rot = HUGE_VAL;
#pragma omp parallel for schedule(static) reduction(min           \
                                                    : trans, rot) \
    reduction(max                                                 \
              : v2max) if (n > kParallelMinDiscs)
  for (long q = 0; q < n; ++q) {
    double kn_sum = wall_k[q], ks_sum = wall_k[q];
    for (uint32_t a = g.start[q]; a < g.start[q + 1]; ++a) {
      const uint32_t k = g.adj[a] >> 1;  // the end's pair
      kn_sum += kn_of[k];
      ks_sum += ks_of[k];
    }
    if (kn_sum <= 0.0) {
      kn_sum = mt_.kn[p.mat[q]];
      ks_sum = mt_.ks[p.mat[q]];
    }
    if (p.inv_m[q] > 0.0) trans = std::min(trans, p.m[q] / kn_sum);
    if (p.inv_i[q] > 0.0 && ks_sum > 0.0)
      rot = std::min(rot, p.inertia[q] / (ks_sum * p.r[q] * p.r[q]));
    v2max = std::max(v2max, p.vx[q] * p.vx[q] + p.vy[q] * p.vy[q]);
  }
  dt = std::min(dt, std::sqrt(trans));
  dt = std::min(dt, std::sqrt(rot));
  // Kinematic limit: the fastest disc crosses at most a quarter of the skin per
  // step (after the safety factor); the guard stops a run at half of it.
  if (v2max > 0.0) dt = std::min(dt, 0.25 * m_.skin / std::sqrt(v2max) / m_.params.sim.dt_safety);
  return dt < 1e300 ? dt : 1.0;
}

size_t Engine::memory_bytes() const {
  size_t b = fields::bytes(m_.p) + fields::bytes(m_.bonds) + fields::bytes(m_.contacts) +
             fields::bytes(m_.wall_contacts);
  auto cap = [](const auto& v) { return v.capacity() * sizeof(v[0]); };
  b += cap(m_.x_ref) + cap(m_.y_ref);
  const Scratch& s = s_;
  for (const auto* v : {&s.cell_start, &s.cell_items, &s.cell_of, &s.plan.start, &s.plan.adj,
                        &s.plan.offset_start, &s.plan.offsets})
    b += cap(*v);
  for (const auto* v :
       {&s.law.kn,      &s.law.ks,      &s.law.mu,         &s.law.cn,    &s.law.cs,
        &s.law.tn,      &s.law.ts,      &s.law.rbar,       &s.law.area,  &s.law.inertia,
        &s.law.kn_area, &s.law.ks_area, &s.law.kn_inertia, &s.ksum,      &s.wfx,
        &s.wfy,         &s.wt,          &s.e_friction,     &s.e_viscous, &s.e_damping,
        &s.e_body})
    b += cap(*v);
  b += fields::bytes(s.next_contacts);
  b += cap(s.cell_discs) + cap(s.candidates) + cap(s.broke) + cap(s.own_a) + cap(s.own_b) +
       cap(s.breaks) + cap(s.hot) + cap(s.ends) + cap(s.merge_keep) + cap(s.merge_loose) +
       cap(s.merge_from) + cap(s.merge_key) + cap(s.plan_keys);
  for (const auto& v : s.pairs) b += cap(v);
  return b;
}

}  // namespace rockcut
