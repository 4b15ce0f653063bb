// rockcut: the stages of a step and the parallel region that runs them (engine.hpp).
//
// A batch of steps runs in one OpenMP parallel region: the pair kernels and the disc pass
// split their lists between the threads, everything else runs on one thread between
// barriers. No sum crosses a thread's share (the pairs and the discs are independent;
// the serial stages sum in a fixed order), so 1 and 2 threads give the same bits.
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <vector>

#include "engine/affinity.hpp"
#include "engine/balance.hpp"
#include "engine/engine.hpp"
#include "engine/neighbor.hpp"
#include "engine/parallel.hpp"
#include "engine/validate.hpp"

namespace rockcut {
namespace {

constexpr int kMaxThreads = ShareBalance::kMaxThreads;

// Thread-seconds the threads of a stage waited for its slowest one.
double waits(int nt, const double* seconds) {
  const double slowest = *std::max_element(seconds, seconds + nt);
  double w = 0.0;
  for (int t = 0; t < nt; ++t) w += slowest - seconds[t];
  return w;
}

// The sum of v over four running sums (lane l takes every fourth entry from l), added as
// (s0 + s1) + (s2 + s3), then the tail: four chains instead of one, so the serial energy
// sums of every step no longer wait on each add. The order is fixed, whatever the threads.
double sum_by_four(const std::vector<double>& v) {
  double a0 = 0.0, a1 = 0.0, a2 = 0.0, a3 = 0.0;
  const size_t n = v.size(), n4 = n - n % 4;
  const double* x = v.data();
  for (size_t k = 0; k < n4; k += 4) a0 += x[k], a1 += x[k + 1], a2 += x[k + 2], a3 += x[k + 3];
  double s = (a0 + a1) + (a2 + a3);
  for (size_t k = n4; k < n; ++k) s += x[k];
  return s;
}

}  // namespace

// A rebuild runs outside the batch's region: the neighbour search opens its own.
void Engine::rebuild() {
  const double t0 = omp_get_wtime();
  rebuild_neighbours(m_, s_);
  plan_pairs(m_, plan_, mt_, s_);
#ifdef ROCKCUT_VALIDATE
  validate_lists(m_, s_, true);
#endif
  packed_at_ = -1;
  rebuilt_ = true;
  ++times_.rebuilds;
  update_timestep();
  times_.neighbour += omp_get_wtime() - t0;
}

void Engine::begin_step() {
  const SimParams& sp = m_.params.sim;
  const double t0 = omp_get_wtime();
  if (!rebuilt_ && sp.dt_every > 0 && m_.step % sp.dt_every == 0) update_timestep();
  rebuilt_ = false;
  // The packed records are the disc pass's; they are packed afresh from the arrays when
  // the engine starts, rebuilds (after invalidate(), the way to say the discs were moved
  // by hand) or finds the step count changed under it.
  const size_t n = m_.p.size();
  if (packed_at_ != m_.step || s_.hot.size() != n) {
    s_.hot.resize(n);
    kernels_.pack(disc_source(m_), s_.hot.data(), 0, n);
  }
  views();
  times_.neighbour += omp_get_wtime() - t0;
}

// The kernels' views of this step (pointers and constants; a rebuild moves the arrays).
void Engine::views() {
  ParticleState& p = m_.p;
  view_.discs = simd::DiscArrays{s_.hot.data()};
  view_.pairs = pair_arrays(m_, s_);
  view_.law = pair_law(m_, mt_, s_);
  view_.energy = simd::PairEnergy{plan_.energy ? s_.e_friction.data() : nullptr,
                                  plan_.energy && plan_.viscous ? s_.e_viscous.data() : nullptr};
  view_.pair_variant = simd::PairVariant{mt_.count == 1, plan_.viscous, plan_.energy};
  simd::DiscUpdate& u = view_.update;
  u = simd::DiscUpdate{};
  u.start = s_.plan.offset_start.data();
  u.offsets = s_.plan.offsets.data();
  u.ends = s_.ends.data();
  u.wfx = s_.wfx.data();
  u.wfy = s_.wfy.data();
  u.wt = s_.wt.data();
  u.m = p.m.data();
  u.inv_m = p.inv_m.data();
  u.inv_i = p.inv_i.data();
  u.fix = p.fix.data();
  u.x_ref = m_.x_ref.data();
  u.y_ref = m_.y_ref.data();
  u.dt = m_.dt;
  u.dt_kick = 0.5 * (dt_last_ + m_.dt);  // equal steps: exactly dt
  u.gx = m_.params.sim.gx;
  u.gy = m_.params.sim.gy;
  u.alpha = plan_.damping == DampingKind::kLocal ? m_.params.sim.local_damping : 0.0;
  u.damping_work = s_.e_damping.data();
  u.body_work = s_.e_body.data();
  u.hot = s_.hot.data();
  view_.disc_variant = simd::DiscVariant{plan_.walls, u.alpha > 0.0, plan_.gravity, plan_.energy};
  u.sink = simd::DiscSink{p.x.data(), p.y.data(),  p.theta.data(), p.vx.data(), p.vy.data(),
                          p.w.data(), p.fx.data(), p.fy.data(),    p.t.data()};
}

size_t Engine::pair_share(int t, int nt, size_t& items) {
  const View& v = view_;
  const size_t nb = m_.contacts.bonded, np = m_.contacts.size();
  size_t b0, b1, c0, c1, broken = 0;
  pair_balance_.share(nb, t, nt, b0, b1);
  pair_balance_.share(np - nb, t, nt, c0, c1);
  items = (b1 - b0) + (c1 - c0);
  if (plan_.bonds == BondModel::kContact)
    broken = kernels_.contact_bonds(v.discs, v.pairs, v.law, v.energy, b0, b1, v.pair_variant);
  if (plan_.bonds == BondModel::kParallel)
    broken = kernels_.parallel_bonds(v.discs, v.pairs, v.law, v.energy, b0, b1, v.pair_variant);
  kernels_.contacts(v.discs, v.pairs, v.law, v.energy, nb + c0, nb + c1, v.pair_variant);
  return broken;
}

void Engine::serial_forces(size_t broken) {
  const double t0 = omp_get_wtime();
  if (plan_.energy) {
    m_.energy.friction += sum_by_four(s_.e_friction);
    m_.energy.viscous += sum_by_four(s_.e_viscous);
  }
  if (broken > 0) record_breaks(m_, s_, plan_, mt_);
  const double t1 = omp_get_wtime();
  if (plan_.walls) wall_forces(m_, s_, plan_, mt_);
  times_.breaks += t1 - t0;
  times_.walls += omp_get_wtime() - t1;
}

double Engine::disc_share(int t, int nt, size_t& items) {
  size_t q0, q1;
  disc_balance_.share(m_.p.size(), t, nt, q0, q1);
  items = q1 - q0;
  const double maxd2 = kernels_.discs(view_.update, q0, q1, view_.disc_variant);
  return maxd2;
}

void Engine::end_step(double maxd2) {
  const SimParams& sp = m_.params.sim;
  const double t0 = omp_get_wtime();
  if (plan_.energy) {
    m_.energy.local_damping += sum_by_four(s_.e_damping);
    m_.energy.body_work += sum_by_four(s_.e_body);
  }
  if (plan_.walls) {
    m_.walls.advance(m_.dt);
    double vmax = 0.0;
    for (const Wall& w : m_.walls.walls) vmax = std::max(vmax, std::hypot(w.vx, w.vy));
    m_.wall_travel += vmax * m_.dt;
  }
  m_.time += m_.dt;
  dt_last_ = m_.dt;
  ++m_.step;
  packed_at_ = m_.step;
  if (sp.guard_every > 0 && m_.step % sp.guard_every == 0) check_stability();
  if (needs_rebuild(m_, maxd2)) m_.need_rebuild = true;
  times_.guard += omp_get_wtime() - t0;
}

int Engine::threads() const {
  // A region per batch costs a few barriers a step: worth it from a few thousand discs
  // (docs/dev/performance.md, "Threads").
  return m_.p.size() >= size_t(kParallelMinDiscs) ? omp_get_max_threads() : 1;
}

// One region per batch: the steps up to the next rebuild (or the end).
void Engine::run(int64_t steps) {
  int64_t done = 0;
  while (done < steps) {
    if (m_.need_rebuild) rebuild();
    done += batch(steps - done);
  }
}

int64_t Engine::batch(int64_t steps) {
  const int nt = std::min(threads(), kMaxThreads);
  int64_t done = 0;
  bool stop = false;
  std::exception_ptr error;
  size_t broken_of[kMaxThreads] = {};
  double maxd2_of[kMaxThreads] = {};
  // Each thread's items and seconds in the two parallel stages of this step, for the
  // shares of the next (balance.hpp).
  size_t pair_n[kMaxThreads] = {}, disc_n[kMaxThreads] = {};
  double pair_s[kMaxThreads] = {}, disc_s[kMaxThreads] = {};
  double t_pairs = 0, t_discs = 0;
  // A serial stage: an exception is kept for the caller and ends the batch (no exception
  // may leave an OpenMP region).
  const auto serial = [&](auto&& stage) {
    try {
      stage();
    } catch (...) {
      error = std::current_exception();
      stop = true;
    }
  };
  const auto begin = [&] {
    begin_step();
    t_pairs = omp_get_wtime();
  };
  const TeamBinding binding(nt);
#pragma omp parallel num_threads(nt)
  {
    const int t = omp_get_thread_num();
    binding.enter(t);
#pragma omp single
    serial(begin);
    while (!stop) {
      const double a = omp_get_wtime();
      broken_of[t] = pair_share(t, nt, pair_n[t]);
      pair_s[t] = omp_get_wtime() - a;
#pragma omp barrier
#pragma omp single
      serial([&] {
        size_t broken = 0;
        for (int u = 0; u < nt; ++u) broken += broken_of[u];
        times_.contacts += omp_get_wtime() - t_pairs;
        if (nt > 1) {
          if (balance_) pair_balance_.update(nt, pair_n, pair_s);
          times_.waits += waits(nt, pair_s);
        }
        serial_forces(broken);
        t_discs = omp_get_wtime();
      });
      if (stop) break;
      const double b = omp_get_wtime();
      maxd2_of[t] = disc_share(t, nt, disc_n[t]);
      disc_s[t] = omp_get_wtime() - b;
#pragma omp barrier
      // The end of this step and the start of the next in one serial stage: one barrier a
      // step fewer (four), the same stages in the same order.
#pragma omp single
      serial([&] {
        double maxd2 = 0.0;
        for (int u = 0; u < nt; ++u) maxd2 = std::max(maxd2, maxd2_of[u]);
        times_.integrate += omp_get_wtime() - t_discs;
        if (nt > 1) {
          if (balance_) disc_balance_.update(nt, disc_n, disc_s);
          times_.waits += waits(nt, disc_s);
        }
        end_step(maxd2);
        ++done;
        stop = done >= steps || m_.need_rebuild;
        if (!stop) begin();
      });
    }
  }
  if (error) std::rethrow_exception(error);
  return done;
}

void Engine::step() { run(1); }

}  // namespace rockcut
