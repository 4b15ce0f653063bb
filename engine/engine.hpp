// rockcut: the time step, assembled from the stages a scene needs.
//
//   step():  [rebuild neighbours and plan if the skin is used up]
//            [re-estimate the critical timestep every dt_every steps]
//            bond forces             (SIMD over the bond list)           if bonds
//            contact forces          (SIMD over the unbonded list)
//            bond breaks -> crack log  (serial, id order; moved pairs)  if any broke
//            wall forces             (serial, (disc id, wall) order)    if walls
//            gather                  (per disc, ascending partner id)
//            damping + integrate     (SIMD over the discs)
//            move walls                                                 if walls
//            stability guard every guard_every steps
#pragma once
#include <stdexcept>
#include <string>

#include "engine/balance.hpp"
#include "engine/diagnostics.hpp"
#include "engine/forces.hpp"
#include "engine/model.hpp"
#include "engine/scratch.hpp"
#include "engine/step_kernels.hpp"

namespace rockcut {

// Wall-clock seconds spent in each stage since the engine was made.
struct StageTimes {
  double neighbour = 0, contacts = 0, breaks = 0, walls = 0, integrate = 0, guard = 0;
  // Thread-seconds the threads of the two parallel stages waited for the slowest one.
  double waits = 0;
  int64_t rebuilds = 0, dt_estimates = 0;
};

class Engine {
 public:
  // Prepares the scratch buffers, the plan and the first timestep. The model must
  // outlive the engine. Call again (make a new Engine) after adding or removing discs.
  explicit Engine(Model& m);
  // The same with the kernels of one instruction set (simd::kernels_for): every compiled
  // set must give the same bits (tests/engine/test_golden.cpp).
  Engine(Model& m, const simd::KernelSet& kernels);

  void step();
  // The steps run in one parallel region (a step is one region of its own).
  void run(int64_t steps);

  // Critical timestep estimate of the current contacts (before the safety factor).
  double estimate_critical_dt();
  // Throws Unstable with a diagnosis if the state is not finite or has run away.
  void check_stability() const { rockcut::check_stability(m_); }

  const StepPlan& plan() const { return plan_; }
  const StageTimes& times() const { return times_; }
  // Bytes held by every per-disc, per-contact and per-bond array of the model and
  // of the engine's scratch (capacities, not sizes).
  size_t memory_bytes() const;
  Model& model() { return m_; }
  // Fixes the threads' shares of the pairs and of the discs in these proportions, with no
  // balancing after: any split gives the same bits, and tests check it
  // (EngineShares.AnySplitBetweenTheThreadsGivesTheSameBits).
  void fix_shares(int nt, const double* weights) {
    pair_balance_.set(nt, weights);
    disc_balance_.set(nt, weights);
    balance_ = false;
  }
  // Forces a neighbour rebuild at the next step (after moving discs by hand).
  void invalidate() { m_.need_rebuild = true; }
  // Set once a warning about a user timestep above the estimate has been printed.
  bool warned_dt = false;

 private:
  void update_timestep();
  double pair_stiffness(size_t k, size_t pm) const;
  // The stages of a step (engine_step.cpp): serial ones run on one thread, the *_share
  // ones on thread t of nt, each on its share of the pairs or the discs.
  void rebuild();
  int64_t batch(int64_t steps);
  void begin_step();
  void views();
  // Each also stores the number of items thread t took.
  size_t pair_share(int t, int nt, size_t& items);
  void serial_forces(size_t broken);
  double disc_share(int t, int nt, size_t& items);
  void end_step(double maxd2);
  int threads() const;
  // The step before's dt. Velocities live at half steps, so the kick between two of
  // them spans the mean of the two steps around the force; a re-estimate inside a
  // contact then keeps the scheme second order.
  double dt_last_ = 0.0;

  // The kernels' views of the model, refreshed at each step's start.
  struct View {
    simd::DiscArrays discs;
    simd::PairArrays pairs;
    simd::PairLaw law;
    simd::PairEnergy energy;
    simd::PairVariant pair_variant;
    simd::DiscUpdate update;
    simd::DiscVariant disc_variant;
  };

  Model& m_;
  const simd::KernelSet& kernels_;
  int64_t packed_at_ = -1;  // the step whose disc state the packed records hold
  bool rebuilt_ = false;    // this step's rebuild estimated dt already
  View view_{};
  // The threads' shares of the pairs and of the discs, following their measured speeds.
  ShareBalance pair_balance_, disc_balance_;
  bool balance_ = share_balance_wanted();
  Scratch s_;
  StepPlan plan_;
  MaterialTable mt_;
  StageTimes times_;
};

}  // namespace rockcut
