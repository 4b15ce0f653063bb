// rockcut: the "box" scene's model, for benchmarks and the peer comparison.
#pragma once
#include "engine/model.hpp"
#include "io/config.hpp"
#include "setup/specimen.hpp"

namespace rockcut {

// Discs on a jittered lattice in a walled box, relaxed, bonded per box.bond, with
// the top wall moving at box.top_speed_m_s; step, time and the crack log at zero.
// Refused (a ConfigError) when the lattice would hold more than max_discs discs.
Model build_box_model(const Config& cfg, double max_discs = kDefaultMaxDiscs);

// Registers the "box" scene type.
void register_box_scene();

}  // namespace rockcut
