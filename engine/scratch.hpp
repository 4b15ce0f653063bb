// rockcut: transient buffers of the engine, rebuilt or refilled as needed; never
// checkpointed (everything here can be derived from the Model).
#pragma once
#include <cstdint>
#include <vector>

#include "engine/contacts.hpp"
#include "engine/step_kernels.hpp"

namespace rockcut {

// A bond break found by a bond kernel, turned into a CrackEvent after it.
struct BreakEvent {
  uint32_t contact;  // index in the ContactList's bond list
  int kind;          // kernels::BreakKind
};

// Constants of the pair laws per entry of the ContactList, derived at each plan (a
// rebuild, or a step that broke bonds) so the kernels do no table lookup or division
// for them. Empty arrays where the scene does not need them.
struct PairConstants {
  std::vector<double> kn, ks, mu;  // series stiffnesses, friction: more than one material
  std::vector<double> cn, cs;      // viscous dashpots 2 beta sqrt(m k): viscous damping
  std::vector<double> tn, ts;      // bond strengths of the bond list [0, bonded)
  // Parallel bonds of the bond list: kernels::ParallelBondConsts as arrays.
  std::vector<double> rbar, area, inertia, kn_area, ks_area, kn_inertia;
};

// The gather's plan: the pair ends of each disc in ascending partner id (see
// simd::DiscUpdate), built at each plan; adj holds end indices (pair k's are 2k, 2k + 1).
// The disc pass reads its own copy, offsets: each end's offset in doubles into the ends
// (4 an end: no shift in the address), each disc's run padded to an even length with the
// pad end 2 np, whose record is -0.0 (x + -0.0 is x, bit for bit, -0.0 and +0.0 included),
// so that the gather adds two ends a turn with no remainder.
struct GatherPlan {
  std::vector<uint32_t> start, adj;
  std::vector<uint32_t> offset_start, offsets;
};

// A disc as the candidate scan reads it, in cell order.
struct CellDisc {
  double x, y, r;
  uint32_t id, index;
};

struct Scratch {
  // Cell list over the disc bounding box.
  double cell = 0, ox = 0, oy = 0;
  int nx = 0, ny = 0;
  std::vector<uint32_t> cell_start, cell_items, cell_of;
  std::vector<CellDisc> cell_discs;  // cell_items' discs
  // Per-thread buffers (static schedule: thread t owns a contiguous chunk, so
  // concatenating in thread order keeps the global order fixed).
  std::vector<std::vector<uint64_t>> pairs;
  std::vector<uint64_t> candidates, wall_keys;
  ContactList next_contacts;  // the rebuild's new pair list, swapped in (its buffers reused)
  // The rebuild's merge: old entries with and without an intact bond, the new list's
  // source entries and fresh keys.
  std::vector<uint32_t> merge_keep, merge_loose, merge_from;
  std::vector<uint64_t> merge_key;
  std::vector<uint32_t> index_of_id;
  PairConstants law;
  GatherPlan plan;
  std::vector<uint64_t> plan_keys;  // the plan's sort: (partner id << 32 | end), by slot
  std::vector<uint8_t> broke;       // per bond-list entry: kernels::BreakKind of this step
  std::vector<BreakEvent> breaks;
  // Per wall: whether it owns its end A / end B (a shared vertex belongs to one wall).
  std::vector<uint8_t> own_a, own_b;
  // Per disc: the walls' stiffness; per pair: what it counts; for the timestep estimate.
  std::vector<double> ksum, pair_kn, pair_ks;
  // Per disc: force and torque from walls this step, read (and cleared) by the gather.
  std::vector<double> wfx, wfy, wt;
  // The pair kernels' packed disc records, refreshed every step, and their output per end.
  std::vector<simd::DiscHot> hot;
  std::vector<simd::EndForce> ends;
  // Per pair: its discs' record offsets in hot (simd::PairArrays::i, j), at each plan.
  std::vector<uint32_t> hot_i, hot_j;
  // Energy accounting (sized only when it is on): per pair and per disc terms of a step.
  std::vector<double> e_friction, e_viscous, e_damping, e_body;
};

}  // namespace rockcut
