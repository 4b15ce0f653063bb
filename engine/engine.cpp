// rockcut: the time step, assembled from the stages a scene needs.
#include "engine/engine.hpp"

#include <omp.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <sstream>

#include "engine/neighbor.hpp"
#include "engine/parallel.hpp"
#include "kernels/contact_laws.hpp"
#include "kernels/motion.hpp"

namespace rockcut {

Engine::Engine(Model& m) : m_(m) {
  plan_ = plan_for(m_);
  mt_ = material_table(m_.params);
  const size_t n = m_.p.size();
  s_.wfx.assign(n, 0.0);
  s_.wfy.assign(n, 0.0);
  s_.wt.assign(n, 0.0);
  s_.ksum.assign(n, 0.0);
  if (m_.skin <= 0.0) {
    double rmax = 0.0;
    for (double r : m_.p.r) rmax = std::max(rmax, r);
    m_.skin = m_.params.sim.skin_fraction * rmax;
  }
  if (m_.bonds.pb_fn.size() != m_.bonds.size()) {
    m_.bonds.pb_fn.resize(m_.bonds.size(), 0.0);
    m_.bonds.pb_fs.resize(m_.bonds.size(), 0.0);
    m_.bonds.pb_m.resize(m_.bonds.size(), 0.0);
  }
  // A model restored from a checkpoint keeps its lists as they were, so that a
  // resumed run rebuilds (and re-estimates dt) at exactly the same steps.
  if (m_.need_rebuild || m_.contacts.adj_start.size() != n + 1) {
    rebuild_neighbours(m_, s_);
  } else if (!m_.walls.empty()) {
    link_wall_ends(m_.walls, s_);
  }
  if (m_.dt <= 0.0) update_timestep();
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

double Engine::estimate_critical_dt() {
  const ParticleState& p = m_.p;
  const ContactList& c = m_.contacts;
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
  double v2max = 0.0;
#pragma omp parallel for schedule(static) reduction(min   \
                                                    : dt) \
    reduction(max                                         \
              : v2max) if (n > kParallelMinDiscs)
  for (long q = 0; q < n; ++q) {
    double kn_sum = wall_k[q], ks_sum = wall_k[q];
    for (uint32_t a = c.adj_start[q]; a < c.adj_start[q + 1]; ++a) {
      const uint32_t k = c.adj_idx[a], i = c.i[k], j = c.j[k];
      const size_t pm = p.mat[i] * mt_.count + p.mat[j];
      double kk = c.kn[k];
      // Not evaluated yet (a fresh list): rate it by geometry, as the kernel will.
      if (kk <= 0.0) {
        const double dx = p.x[j] - p.x[i], dy = p.y[j] - p.y[i], rs = p.r[i] + p.r[j];
        const bool bonded = c.bond[k] >= 0 && m_.bonds.intact[c.bond[k]];
        if (bonded || dx * dx + dy * dy < rs * rs) kk = mt_.kn_pair[pm];
      }
      if (kk <= 0.0) continue;
      kn_sum += kk;
      ks_sum += mt_.ks_pair[pm];
    }
    if (kn_sum <= 0.0) {
      kn_sum = mt_.kn[p.mat[q]];
      ks_sum = mt_.ks[p.mat[q]];
    }
    if (p.inv_m[q] > 0.0) dt = std::min(dt, std::sqrt(p.m[q] / kn_sum));
    if (p.inv_i[q] > 0.0 && ks_sum > 0.0)
      dt = std::min(dt, std::sqrt(p.inertia[q] / (ks_sum * p.r[q] * p.r[q])));
    v2max = std::max(v2max, p.vx[q] * p.vx[q] + p.vy[q] * p.vy[q]);
  }
  // Kinematic limit: the fastest disc crosses at most a quarter of the skin per
  // step (after the safety factor); the guard stops a run at half of it.
  if (v2max > 0.0) dt = std::min(dt, 0.25 * m_.skin / std::sqrt(v2max) / m_.params.sim.dt_safety);
  return dt < 1e300 ? dt : 1.0;
}

namespace {

// Sum of the contact forces on each disc, damping and the centred-difference update,
// one pass over the discs. kWalls adds the wall forces; kDamp applies local damping;
// kGravity adds m g. Returns the largest squared displacement since the rebuild.
template <bool kWalls, bool kDamp, bool kGravity>
double gather_kernel(Model& m_, Scratch& s_, double alpha) {
  ParticleState& p = m_.p;
  const ContactList& c = m_.contacts;
  const double dt = m_.dt, gx = m_.params.sim.gx, gy = m_.params.sim.gy;
  const long n = static_cast<long>(p.size());
  // Raw restrict pointers: the arrays never alias, and the compiler then keeps the
  // bases in registers instead of reloading them through the vectors after each store.
  const uint32_t* __restrict row = s_.row.data();
  const uint32_t* __restrict col = s_.col.data();
  const uint32_t* __restrict col_idx = s_.col_idx.data();
  const double* __restrict cfx = c.fx.data();
  const double* __restrict cfy = c.fy.data();
  const double* __restrict cti = c.ti.data();
  const double* __restrict ctj = c.tj.data();
  double* __restrict wfx = s_.wfx.data();
  double* __restrict wfy = s_.wfy.data();
  double* __restrict wt = s_.wt.data();
  double* __restrict x = p.x.data();
  double* __restrict y = p.y.data();
  double* __restrict th = p.theta.data();
  double* __restrict vx = p.vx.data();
  double* __restrict vy = p.vy.data();
  double* __restrict w = p.w.data();
  double* __restrict pfx = p.fx.data();
  double* __restrict pfy = p.fy.data();
  double* __restrict pt = p.t.data();
  const double* __restrict mass = p.m.data();
  const double* __restrict inv_m = p.inv_m.data();
  const double* __restrict inv_i = p.inv_i.data();
  const uint8_t* __restrict fixity = p.fix.data();
  const double* __restrict xr = m_.x_ref.data();
  const double* __restrict yr = m_.y_ref.data();
  double maxd2 = 0.0;
#pragma omp parallel for schedule(static) reduction(max : maxd2) if (n > kParallelMinDiscs)
  for (long q = 0; q < n; ++q) {
    double fx = 0.0, fy = 0.0, t = 0.0;
    if (kGravity) fx = mass[q] * gx, fy = mass[q] * gy;
    if (kWalls) {
      fx += wfx[q];
      fy += wfy[q];
      t += wt[q];
      wfx[q] = wfy[q] = wt[q] = 0.0;
    }
    // Contacts where q is j (force +f), then where q is i (force -f): the CSR order.
    for (uint32_t a = col[q]; a < col[q + 1]; ++a) {
      const uint32_t k = col_idx[a];
      fx += cfx[k];
      fy += cfy[k];
      t += ctj[k];
    }
    for (uint32_t k = row[q]; k < row[q + 1]; ++k) {
      fx -= cfx[k];
      fy -= cfy[k];
      t += cti[k];
    }
    pfx[q] = fx;
    pfy[q] = fy;
    pt[q] = t;
    double ux = vx[q], uy = vy[q], uw = w[q];
    if (kDamp) {
      fx = kernels::local_damping(fx, ux, alpha);
      fy = kernels::local_damping(fy, uy, alpha);
      t = kernels::local_damping(t, uw, alpha);
    }
    const uint8_t fix = fixity[q];
    if (!(fix & kFixX)) ux = kernels::advance_velocity(ux, fx, inv_m[q], dt);
    if (!(fix & kFixY)) uy = kernels::advance_velocity(uy, fy, inv_m[q], dt);
    if (!(fix & kFixRot)) uw = kernels::advance_velocity(uw, t, inv_i[q], dt);
    vx[q] = ux;
    vy[q] = uy;
    w[q] = uw;
    const double nx = x[q] + ux * dt, ny = y[q] + uy * dt;
    x[q] = nx;
    y[q] = ny;
    th[q] += uw * dt;
    const double ddx = nx - xr[q], ddy = ny - yr[q];
    maxd2 = std::max(maxd2, ddx * ddx + ddy * ddy);
  }
  return maxd2;
}

template <bool kWalls, bool kDamp>
double gather_gravity(Model& m, Scratch& s, double alpha, bool gravity) {
  return gravity ? gather_kernel<kWalls, kDamp, true>(m, s, alpha)
                 : gather_kernel<kWalls, kDamp, false>(m, s, alpha);
}

}  // namespace

double Engine::gather_and_integrate() {
  const size_t n = m_.p.size();
  // Someone changed the contact list by hand since the rebuild: re-derive the plan.
  if (s_.row.size() != n + 1 || s_.row[n] != m_.contacts.size() ||
      s_.col_idx.size() != m_.contacts.size())
    build_gather_plan(n, m_.contacts, s_);
  const double alpha = plan_.damping == DampingKind::kLocal ? m_.params.sim.local_damping : 0.0;
  const bool g = m_.params.sim.gx != 0.0 || m_.params.sim.gy != 0.0;
  if (plan_.walls)
    return alpha > 0.0 ? gather_gravity<true, true>(m_, s_, alpha, g)
                       : gather_gravity<true, false>(m_, s_, alpha, g);
  return alpha > 0.0 ? gather_gravity<false, true>(m_, s_, alpha, g)
                     : gather_gravity<false, false>(m_, s_, alpha, g);
}

void Engine::step() {
  const SimParams& sp = m_.params.sim;
  double t0 = omp_get_wtime();
  if (m_.need_rebuild) {
    rebuild_neighbours(m_, s_);
    ++times_.rebuilds;
    update_timestep();
  } else if (sp.dt_every > 0 && m_.step % sp.dt_every == 0) {
    update_timestep();
  }
  double t1 = omp_get_wtime();
  times_.neighbour += t1 - t0;
  contact_forces(m_, s_, plan_, mt_);
  double t2 = omp_get_wtime();
  times_.contacts += t2 - t1;
  if (plan_.bonds != BondModel::kNone) record_breaks(m_, s_, mt_);
  double t3 = omp_get_wtime();
  times_.breaks += t3 - t2;
  if (plan_.walls) wall_forces(m_, s_, mt_);
  double t4 = omp_get_wtime();
  times_.walls += t4 - t3;
  const double maxd2 = gather_and_integrate();
  if (plan_.walls) {
    m_.walls.advance(m_.dt);
    double vmax = 0.0;
    for (const Wall& w : m_.walls.walls) vmax = std::max(vmax, std::hypot(w.vx, w.vy));
    m_.wall_travel += vmax * m_.dt;
  }
  double t5 = omp_get_wtime();
  times_.integrate += t5 - t4;
  m_.time += m_.dt;
  ++m_.step;
  if (sp.guard_every > 0 && m_.step % sp.guard_every == 0) check_stability();
  if (needs_rebuild(m_, maxd2)) m_.need_rebuild = true;
  times_.guard += omp_get_wtime() - t5;
}

namespace {
template <class T>
size_t cap(const std::vector<T>& v) {
  return v.capacity() * sizeof(T);
}
}  // namespace

size_t Engine::memory_bytes() const {
  const ParticleState& p = m_.p;
  size_t b = cap(p.x) + cap(p.y) + cap(p.vx) + cap(p.vy) + cap(p.w) + cap(p.theta) + cap(p.fx) +
             cap(p.fy) + cap(p.t) + cap(p.r) + cap(p.inv_m) + cap(p.inv_i) + cap(p.m) +
             cap(p.inertia) + cap(p.x0) + cap(p.y0) + cap(p.mat) + cap(p.fix) + cap(p.id);
  const BondState& bs = m_.bonds;
  b += cap(bs.i) + cap(bs.j) + cap(bs.tn) + cap(bs.ts) + cap(bs.intact) + cap(bs.break_step) +
       cap(bs.pb_fn) + cap(bs.pb_fs) + cap(bs.pb_m);
  const ContactList& c = m_.contacts;
  b += cap(c.i) + cap(c.j) + cap(c.fn) + cap(c.fs) + cap(c.bond) + cap(c.fx) + cap(c.fy) +
       cap(c.ti) + cap(c.tj) + cap(c.kn) + cap(c.adj_start) + cap(c.adj_idx) + cap(c.adj_sign);
  const WallContactList& wc = m_.wall_contacts;
  b += cap(wc.p) + cap(wc.w) + cap(wc.fn) + cap(wc.fs) + cap(m_.x_ref) + cap(m_.y_ref);
  b += cap(s_.cell_start) + cap(s_.cell_items) + cap(s_.ksum) + cap(s_.wfx) + cap(s_.wfy) +
       cap(s_.wt) + cap(s_.own_a) + cap(s_.own_b);
  for (const auto& v : s_.pairs) b += cap(v);
  for (const auto& v : s_.breaks) b += cap(v);
  return b;
}

void Engine::run(int64_t steps) {
  for (int64_t k = 0; k < steps; ++k) step();
}

}  // namespace rockcut
