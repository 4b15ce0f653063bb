// rockcut: cell-list neighbour search and the persistent contact lists.
#pragma once
#include "engine/model.hpp"
#include "engine/scratch.hpp"

namespace rockcut {

// Rebuilds the pair list: the intact bonds (the bond list), then every other pair closer
// than r_i + r_j + skin (the unbonded list), each sorted by (i, j) with i the disc of the
// lower id; a surviving pair keeps its forces, found by its (i, j) key; every pair's
// last-evaluation outputs are cleared. Then the disc-wall list. Does not plan the step
// (engine/plan.hpp does).
void rebuild_neighbours(Model& m, Scratch& s);

// Moves every pair that holds an intact bond into the bond list and every other pair out
// of it, keeping each list in key order and every pair's forces and outputs: for bonds
// installed (or a list edited) since the last rebuild, without a search.
void partition_bonds(Model& m);

// True when some disc (or wall) moved far enough that a pair may have entered the
// skin: 2 max|dx| >= skin or max|dx| + wall travel >= skin.
bool needs_rebuild(const Model& m, double max_disp2);

// Brute-force O(N^2) reference of the candidate keys (pair_key of the two indices, the
// lower id first), sorted, for tests.
std::vector<uint64_t> brute_force_pairs(const ParticleState& p, double skin);

inline uint64_t pair_key(uint32_t i, uint32_t j) { return (uint64_t(i) << 32) | j; }

// Marks which wall owns each shared end of walls of one group.
void link_wall_ends(const WallSet& walls, Scratch& s);

}  // namespace rockcut
