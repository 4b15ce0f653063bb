// rockcut: the force stages of one step.
#pragma once
#include "engine/model.hpp"
#include "engine/scratch.hpp"

namespace rockcut {

// Which stages a scene needs, fixed when the run starts (compile-time variants of
// the kernels are picked from it, so an unbonded scene runs no bond code).
struct StepPlan {
  BondModel bonds = BondModel::kNone;
  bool walls = false;
  bool gravity = false;
  DampingKind damping = DampingKind::kLocal;
};
StepPlan plan_for(const Model& m);

// Per-material constants the kernels read, flattened for the hot loops.
struct MaterialTable {
  std::vector<double> kn, ks, mu, pb_lambda, pb_kn, pb_ks;
  // Per material pair (a * count + b): series kn, ks and the smaller friction, so the
  // contact kernel does no division for them.
  size_t count = 0;
  std::vector<double> kn_pair, ks_pair, mu_pair;
};
MaterialTable material_table(const Params& params);

// Disc-disc contact (and bond) forces of every pair in the list; bond breaks are
// appended to s.breaks per thread.
void contact_forces(Model& m, Scratch& s, const StepPlan& plan, const MaterialTable& mt);

// Turns the kernel's break events into CrackEvents (serial, in contact order).
void record_breaks(Model& m, Scratch& s, const MaterialTable& mt);

// Disc-wall forces, accumulated into s.wfx/wfy/wt, and per-group force and moment.
void wall_forces(Model& m, Scratch& s, const MaterialTable& mt);

}  // namespace rockcut
