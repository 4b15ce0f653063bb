// rockcut: the "box" scene's model, for benchmarks and the peer comparison.
#pragma once
#include "engine/model.hpp"
#include "io/config.hpp"

namespace rockcut {

// Discs on a jittered lattice in a walled box, relaxed, bonded per box.bond, with
// the top wall moving at box.top_speed_m_s; step, time and the crack log at zero.
Model build_box_model(const Config& cfg);

// Registers the "box" scene type.
void register_box_scene();

}  // namespace rockcut
