// rockcut: the order in which the engine stores discs.
//
// A packing generated at random stores its discs in random order, so the two discs of
// a pair sit far apart in memory and every pair misses the cache. Model builders (the
// cut block, the lab specimens, the box) therefore store the discs along a Morton
// curve once the model is built. Every sum of the step runs in disc-id order
// (engine/diagnostics.hpp's state hash is independent of it), so the order changes no
// bit of a result, only the speed; outputs name discs by their ids.
#pragma once
#include <cstdint>
#include <vector>

#include "engine/model.hpp"

namespace rockcut {

// from[k] = the disc stored at k in the Morton order of the disc centres (cells of the
// largest diameter; a stable sort, so equal cells keep their order).
std::vector<uint32_t> spatial_order(const ParticleState& p);

// Stores disc from[k] at k: every per-disc array, the bonds (renamed and sorted by their
// discs), the pairs (renamed, each list sorted), the wall pairs and the crack log. The
// model's state is the same, only stored in another order; make a new Engine after.
// Arrays a driver keeps per disc must be permuted with the same from[].
void reorder(Model& m, const std::vector<uint32_t>& from);

// reorder(m, spatial_order(m.p)).
void reorder_spatially(Model& m);

}  // namespace rockcut
