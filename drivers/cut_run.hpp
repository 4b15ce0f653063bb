// rockcut: driving a cut: the pick advances, the force history, crack maps, movie
// frames and HDF5 frames are taken at fixed penetrations, checkpoints on a clock.
#pragma once
#include "drivers/scene.hpp"

namespace rockcut {

// Runs the cut scene of cfg into opt.out_dir; returns the exit code.
int run_cut(const Config& cfg, const RunOptions& opt);
// Registers the "cut" scene type.
void register_cut_scene();

}  // namespace rockcut
