// rockcut: transient buffers of the engine, rebuilt or refilled as needed; never
// checkpointed (everything here can be derived from the Model).
#pragma once
#include <cstdint>
#include <vector>

namespace rockcut {

// A bond break found by the contact kernel, turned into a CrackEvent after it.
struct BreakEvent {
  uint32_t contact;
  int kind;       // kernels::BreakKind
  double energy;  // [J]
};

struct Scratch {
  // Cell list over the disc bounding box.
  double cell = 0, ox = 0, oy = 0;
  int nx = 0, ny = 0;
  std::vector<uint32_t> cell_start, cell_items;
  // Per-thread buffers (static schedule: thread t owns a contiguous chunk, so
  // concatenating in thread order keeps the global order fixed).
  std::vector<std::vector<uint64_t>> pairs;
  std::vector<std::vector<BreakEvent>> breaks;
  // Per wall: whether it owns its end A / end B (a shared vertex belongs to one wall).
  std::vector<uint8_t> own_a, own_b;
  // Per disc: sum of active contact stiffness, for the timestep estimate.
  std::vector<double> ksum;
  // Per disc: force and torque from walls this step, read (and cleared) by the gather.
  std::vector<double> wfx, wfy, wt;
  // Gather plan, built with the adjacency: contacts are sorted by (i, j), so those
  // where disc q is i are the contiguous range [row[q], row[q+1]); those where q is
  // j are listed in col_idx[col[q] .. col[q+1]), in contact order. Same summation
  // order as ContactList's CSR, without its sign array and branch.
  std::vector<uint32_t> row, col, col_idx, pairs_fill;
};

}  // namespace rockcut
