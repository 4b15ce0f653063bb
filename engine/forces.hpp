// rockcut: the force stages of one step, and the plan they run on.
#pragma once
#include "engine/model.hpp"
#include "engine/scratch.hpp"
#include "engine/step_kernels.hpp"
#include "kernels/contact_laws.hpp"

namespace rockcut {

// Which stages a scene needs, fixed when the run starts (compile-time variants of
// the kernels are picked from it, so an unbonded scene runs no bond code).
struct StepPlan {
  BondModel bonds = BondModel::kNone;
  bool walls = false;
  bool gravity = false;
  DampingKind damping = DampingKind::kLocal;
  bool viscous = false;  // viscous dashpots with beta > 0
  bool energy = false;   // keep the energy ledger
};
StepPlan plan_for(const Model& m);

// Per-material constants, flattened.
struct MaterialTable {
  std::vector<double> kn, ks, mu, pb_lambda, pb_kn, pb_ks;
  // Per material pair (a * count + b): series kn, ks and the smaller friction.
  size_t count = 0;
  std::vector<double> kn_pair, ks_pair, mu_pair;
  size_t pair(uint16_t a, uint16_t b) const { return size_t(a) * count + b; }
};
MaterialTable material_table(const Params& params);

// The parallel bond constants of the pair (i, j) (i the disc of the lower id).
kernels::ParallelBondConsts parallel_bond_consts(const Model& m, const MaterialTable& mt,
                                                 uint32_t i, uint32_t j);

// Derives what the kernels read from the pair list: the per-pair law constants and the
// gather plan. Call after every change of the list (a rebuild, moved pairs).
void plan_pairs(const Model& m, const StepPlan& plan, const MaterialTable& mt, Scratch& s);

// The kernels' view of the model and the scratch.
simd::DiscSource disc_source(const Model& m);
simd::PairArrays pair_arrays(Model& m, Scratch& s);
simd::PairLaw pair_law(const Model& m, const MaterialTable& mt, const Scratch& s);

// Turns the bond kernel's breaks into CrackEvents (in the order of the discs' ids),
// stores the forces after each break, adds the released energy to the ledger, and marks
// the broken pairs dead in the bond list (the next rebuild moves them). Serial.
void record_breaks(Model& m, Scratch& s, const StepPlan& plan, const MaterialTable& mt);

// Disc-wall forces, accumulated into s.wfx/wfy/wt, and per-group force and moment.
void wall_forces(Model& m, Scratch& s, const StepPlan& plan, const MaterialTable& mt);

}  // namespace rockcut
