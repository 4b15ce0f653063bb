// rockcut: cell-list neighbour search and the persistent contact lists.
#pragma once
#include "engine/model.hpp"
#include "engine/scratch.hpp"

namespace rockcut {

// Rebuilds the disc-disc pair list (pairs closer than r_i + r_j + skin, plus every
// pair still held by an intact bond), carrying each surviving contact's force
// history by its (i, j) key, then the CSR adjacency and the disc-wall list.
void rebuild_neighbours(Model& m, Scratch& s);

// The gather plan of s (row, col, col_idx) from the contact list.
void build_gather_plan(size_t n, const ContactList& c, Scratch& s);

// True when some disc (or wall) moved far enough that a pair may have entered the
// skin: 2 max|dx| >= skin or max|dx| + wall travel >= skin.
bool needs_rebuild(const Model& m, double max_disp2);

// Brute-force O(N^2) reference of the candidate keys, for tests.
std::vector<uint64_t> brute_force_pairs(const ParticleState& p, double skin);

inline uint64_t pair_key(uint32_t i, uint32_t j) { return (uint64_t(i) << 32) | j; }

// Marks which wall owns each shared end of walls of one group.
void link_wall_ends(const WallSet& walls, Scratch& s);

}  // namespace rockcut
