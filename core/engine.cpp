// rockcut: the time step, assembled from the stages a scene needs.
#include "core/engine.hpp"

#include <omp.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <sstream>

#include "core/neighbor.hpp"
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
  std::vector<double> wall_k(n, 0.0);
  for (size_t q = 0; q < m_.wall_contacts.size(); ++q)
    if (m_.wall_contacts.fn[q] > 0.0) {
      const Wall& wl = m_.walls.walls[m_.wall_contacts.w[q]];
      wall_k[m_.wall_contacts.p[q]] += kernels::series(mt_.kn[p.mat[m_.wall_contacts.p[q]]], wl.kn);
    }
  double dt = 1e300;
  // Translation: sqrt(m / sum k_n); rotation: sqrt(I / (r^2 sum k_s)) (PFC's estimate).
  // A disc with no contact is rated by its own stiffness, so its first contact is safe.
#pragma omp parallel for schedule(static) reduction(min : dt) if (n > 2048)
  for (long q = 0; q < n; ++q) {
    double kn_sum = wall_k[q], ks_sum = wall_k[q];
    for (uint32_t a = c.adj_start[q]; a < c.adj_start[q + 1]; ++a) {
      const uint32_t k = c.adj_idx[a];
      if (c.kn[k] <= 0.0) continue;
      kn_sum += c.kn[k];
      ks_sum += kernels::series(mt_.ks[p.mat[c.i[k]]], mt_.ks[p.mat[c.j[k]]]);
    }
    if (kn_sum <= 0.0) {
      kn_sum = mt_.kn[p.mat[q]];
      ks_sum = mt_.ks[p.mat[q]];
    }
    if (p.inv_m[q] > 0.0) dt = std::min(dt, std::sqrt(p.m[q] / kn_sum));
    if (p.inv_i[q] > 0.0 && ks_sum > 0.0)
      dt = std::min(dt, std::sqrt(p.inertia[q] / (ks_sum * p.r[q] * p.r[q])));
  }
  return dt < 1e300 ? dt : 1.0;
}

double Engine::gather_and_integrate() {
  ParticleState& p = m_.p;
  const ContactList& c = m_.contacts;
  const SimParams& sp = m_.params.sim;
  const double dt = m_.dt, gx = sp.gx, gy = sp.gy;
  const double alpha = plan_.damping == DampingKind::kLocal ? sp.local_damping : 0.0;
  const bool walls = plan_.walls;
  const long n = static_cast<long>(p.size());
  double maxd2 = 0.0;
#pragma omp parallel for schedule(static) reduction(max : maxd2) if (n > 2048)
  for (long q = 0; q < n; ++q) {
    double fx = p.m[q] * gx, fy = p.m[q] * gy, t = 0.0;
    if (walls) {
      fx += s_.wfx[q];
      fy += s_.wfy[q];
      t += s_.wt[q];
      s_.wfx[q] = s_.wfy[q] = s_.wt[q] = 0.0;
    }
    for (uint32_t a = c.adj_start[q]; a < c.adj_start[q + 1]; ++a) {
      const uint32_t k = c.adj_idx[a];
      const double sg = c.adj_sign[a];
      fx += sg * c.fx[k];
      fy += sg * c.fy[k];
      t += sg > 0 ? c.tj[k] : c.ti[k];
    }
    p.fx[q] = fx;
    p.fy[q] = fy;
    p.t[q] = t;
    const uint8_t fix = p.fix[q];
    if (alpha > 0.0) {
      fx = kernels::local_damping(fx, p.vx[q], alpha);
      fy = kernels::local_damping(fy, p.vy[q], alpha);
      t = kernels::local_damping(t, p.w[q], alpha);
    }
    if (!(fix & kFixX)) p.vx[q] = kernels::advance_velocity(p.vx[q], fx, p.inv_m[q], dt);
    if (!(fix & kFixY)) p.vy[q] = kernels::advance_velocity(p.vy[q], fy, p.inv_m[q], dt);
    if (!(fix & kFixRot)) p.w[q] = kernels::advance_velocity(p.w[q], t, p.inv_i[q], dt);
    p.x[q] += p.vx[q] * dt;
    p.y[q] += p.vy[q] * dt;
    p.theta[q] += p.w[q] * dt;
    const double ddx = p.x[q] - m_.x_ref[q], ddy = p.y[q] - m_.y_ref[q];
    maxd2 = std::max(maxd2, ddx * ddx + ddy * ddy);
  }
  return maxd2;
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

void Engine::run(int64_t steps) {
  for (int64_t k = 0; k < steps; ++k) step();
}

}  // namespace rockcut
