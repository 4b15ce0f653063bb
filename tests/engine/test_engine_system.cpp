// Whole-engine tests: energy and momentum conservation, neighbour search against
// brute force, determinism across thread counts, the stability guard.
#include <gtest/gtest.h>
#include <omp.h>
#include <sched.h>

#include <algorithm>
#include <random>

#include "engine/neighbor.hpp"
#include "tests/support/engine_fixture.hpp"

using namespace rockcut;
using rockcut::test::make_model;

// n discs on a jittered lattice with random velocities, optionally in a box.
static Model gas(int side, bool walls, double mu, uint64_t seed, double s = 2.4e-3) {
  Model m = make_model(1e7, 1e7, mu);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> ur(0.8e-3, 1.0e-3), uv(-0.5, 0.5);
  for (int a = 0; a < side; ++a)
    for (int b = 0; b < side; ++b) {
      const size_t k = m.p.add((a + 0.5) * s, (b + 0.5) * s, ur(rng), 2700, 1, 0);
      m.p.vx[k] = uv(rng);
      m.p.vy[k] = uv(rng);
      m.p.w[k] = 100 * uv(rng);
    }
  if (walls) {
    const double L = side * s;
    const double pts[5][2] = {{0, 0}, {L, 0}, {L, L}, {0, L}, {0, 0}};
    for (int q = 0; q < 4; ++q) {
      Wall w;
      w.ax = pts[q][0];
      w.ay = pts[q][1];
      w.bx = pts[q + 1][0];
      w.by = pts[q + 1][1];
      w.kn = w.ks = 1e7;
      w.mu = mu;
      w.group = m.walls.group("box");
      m.walls.walls.push_back(w);
    }
  }
  return m;
}

TEST(EngineSystem, EnergyConservedWithoutDampingOrFriction) {
  Model m = gas(32, true, 0.0, 7);  // 1024 discs
  m.params.sim.dt_safety = 0.1;
  Engine e(m);
  e.run(10);
  const double e0 = kinetic_energy(m.p) + strain_energy(m);
  double worst = 0.0;
  for (int k = 0; k < 100; ++k) {
    e.run(100);
    const double en = kinetic_energy(m.p) + strain_energy(m);
    worst = std::max(worst, std::fabs(en - e0) / e0);
  }
  EXPECT_EQ(m.step, 10010);
  EXPECT_LT(worst, 1e-3);
}

TEST(EngineSystem, MomentumConservedWithoutWallsOrGravity) {
  Model m = gas(20, false, 0.5, 3);
  m.params.sim.damping = DampingKind::kNone;
  auto momentum = [&](double& px, double& py) {
    px = py = 0;
    for (size_t k = 0; k < m.p.size(); ++k) px += m.p.m[k] * m.p.vx[k], py += m.p.m[k] * m.p.vy[k];
  };
  double px0, py0, px1, py1;
  momentum(px0, py0);
  Engine e(m);
  e.run(2000);
  momentum(px1, py1);
  double scale = 0;
  for (size_t k = 0; k < m.p.size(); ++k) scale += m.p.m[k] * std::hypot(m.p.vx[k], m.p.vy[k]);
  EXPECT_NEAR(px1, px0, 1e-12 * scale);
  EXPECT_NEAR(py1, py0, 1e-12 * scale);
}

// The pair list equals an all-pairs search, also after many rebuilds.
TEST(EngineSystem, PairListMatchesBruteForce) {
  Model m = gas(24, true, 0.3, 11);
  m.params.sim.damping = DampingKind::kNone;
  Engine e(m);
  int checked = 0;
  for (int round = 0; round < 20; ++round) {
    e.run(97);
    m.need_rebuild = true;
    e.step();  // rebuilds with the current positions at the start of the step
    // Compare with the positions of the rebuild: the reference positions.
    ParticleState ref = m.p;
    ref.x = m.x_ref;
    ref.y = m.y_ref;
    std::vector<uint64_t> got;
    for (size_t k = 0; k < m.contacts.size(); ++k)
      got.push_back(pair_key(m.contacts.i[k], m.contacts.j[k]));
    EXPECT_EQ(got, brute_force_pairs(ref, m.skin));
    ++checked;
  }
  EXPECT_EQ(checked, 20);
}

// 19,600 discs and ~20,000 pairs: above the sizes where the stages go parallel.
static uint64_t run_hash(int threads) {
  omp_set_num_threads(threads);
  Model m = gas(140, true, 0.5, 5, 2.05e-3);
  m.params.sim.damping = DampingKind::kLocal;
  Engine e(m);
  e.run(400);
  EXPECT_GT(m.contacts.size(), 16384u);
  return state_hash(m);
}

TEST(EngineSystem, BitIdenticalOnOneAndTwoThreads) {
  const uint64_t h1 = run_hash(1), h2 = run_hash(2), h2b = run_hash(2);
  omp_set_num_threads(2);
  EXPECT_EQ(h1, h2);
  EXPECT_EQ(h2, h2b);
}

TEST(EngineSystem, TooLargeTimestepTripsTheGuard) {
  Model m = gas(10, true, 0.5, 2);
  m.params.sim.dt_user = 1e-3;  // hundreds of times the critical step
  m.params.sim.guard_every = 10;
  Engine e(m);
  e.warned_dt = true;
  try {
    e.run(5000);
    FAIL() << "no instability detected";
  } catch (const Unstable& u) {
    const std::string what = u.what();

    EXPECT_NE(what.find("disc"), std::string::npos) << what;
    EXPECT_NE(what.find("stable timestep would be at most"), std::string::npos) << what;
  }
  // Stopped before any NaN reached the state.
  for (size_t k = 0; k < m.p.size(); ++k) ASSERT_TRUE(std::isfinite(m.p.x[k]));
}

// The engine binds a team that fills the allowed CPUs (engine/affinity.hpp) only for the
// batch: the thread that stepped it gets its own CPU set back, so that the threads and
// processes it starts later (the movie encoder, a sweep's runs) are not held to one CPU.
TEST(EngineSystem, SteppingThreadGetsItsCpuSetBack) {
  cpu_set_t before, after;
  ASSERT_EQ(sched_getaffinity(0, sizeof before, &before), 0);
  const int cpus = CPU_COUNT(&before);
  omp_set_num_threads(std::max(2, cpus));
  Model m = gas(48, true, 0.5, 9);  // 2,304 discs: a parallel batch
  Engine e(m);
  e.run(20);
  ASSERT_EQ(sched_getaffinity(0, sizeof after, &after), 0);
  EXPECT_TRUE(CPU_EQUAL(&before, &after)) << CPU_COUNT(&after) << " of " << cpus << " CPUs left";
  omp_set_num_threads(2);
}
