// rockcut: the general scene "discs": any discs (listed, from a file, on a lattice or
// packed), any walls (segments, polylines, arcs, each moving or spinning), optional
// bonds, gravity and a run length. This header builds its model; scene_discs.* runs it.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "engine/model.hpp"
#include "io/config.hpp"

namespace rockcut {

Schema discs_schema();

// The model of a "discs" scene at step 0: materials, discs (by id), walls, bonds.
// Errors name the file, the key (or row and field) and the value.
Model build_discs_model(const Config& cfg);

// How long the scene runs: a step count or a simulated time (exactly one is set).
struct RunLength {
  int64_t steps = 0;
  double time = 0;  // [s]
};
RunLength discs_run_length(const Config& cfg);

// Per wall of the model (a polyline is one wall per edge), the time it stops moving
// (its row's move_until_s; 0 for never).
std::vector<double> discs_wall_stop_times(const Config& cfg);

}  // namespace rockcut
