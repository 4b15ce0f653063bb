// rockcut: persistent disc-disc and disc-wall contact lists.
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

namespace rockcut {

// Pairs i < j within the neighbour cutoff (or bonded), sorted by (i, j). The
// shear force history fs lives here and is carried across rebuilds by key.
struct ContactList {
  std::vector<uint32_t> i, j;
  std::vector<double> fn;     // normal force, compression positive [N]
  std::vector<double> fs;     // shear force along t = (-n_y, n_x) [N]
  std::vector<int32_t> bond;  // index into BondState, -1 if none
  // Per-step scratch written by the contact kernel and read by the gather.
  std::vector<double> fx, fy;  // force on j (on i it is minus this) [N]
  std::vector<double> ti, tj;  // torques on i and j [N m]
  std::vector<double> kn;      // series normal stiffness of an active contact, else 0 [N/m]
  // CSR adjacency built at each rebuild: the contacts of disc p are
  // adj_idx[adj_start[p] .. adj_start[p+1]); sign is +1 where p is j, -1 where p is i.
  std::vector<uint32_t> adj_start, adj_idx;
  std::vector<int8_t> adj_sign;

  size_t size() const { return i.size(); }
  void resize(size_t n);
};

// Disc-wall pairs within the cutoff, sorted by (disc, wall).
struct WallContactList {
  std::vector<uint32_t> p, w;
  std::vector<double> fn, fs;  // [N]
  size_t size() const { return p.size(); }
};

}  // namespace rockcut
