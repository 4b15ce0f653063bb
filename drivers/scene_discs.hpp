// rockcut: the general scene "discs" (docs/user/discs-scene.md): its run and outputs
// (history.csv, trajectory.csv, walls.csv, results.h5, summary.json).
#pragma once

namespace rockcut {

// Registers the "discs" scene type.
void register_discs_scene();

}  // namespace rockcut
