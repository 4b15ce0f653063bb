// rockcut: the pick-cutting scene (docs/dev/model.md, "Pick and cutting scene";
// Fig. 5).
#pragma once
#include <string>
#include <vector>

#include "drivers/scene.hpp"
#include "engine/model.hpp"
#include "io/config.hpp"
#include "setup/material_io.hpp"
#include "setup/pick.hpp"
#include "setup/specimen.hpp"

namespace rockcut {

// Everything a cut needs that follows from its scene keys (no state).
struct CutSetup {
  Material mat;
  SpecimenSpec spec;         // the packing (larger than the block when carved)
  double block_width = 0;    // the block the pick cuts [m]
  double block_height = 0;   // [m]
  CalibrationRecord record;  // the material's calibrated macro properties
  std::string material_path;
  PickParams pick;              // at the start of the cut
  double speed = 0;             // pick speed along +x [m/s]
  double stop_penetration = 0;  // [m]
  double stop_travel = 0;       // [m]; > 0 overrides stop_penetration
  int64_t settle_steps = 0;     // free cycles of the bonded block before the cut
  int settle_cracks = 0;        // bonds the settling broke (dropped; not in the crack log)
  int settle_loose = 0;         // discs it left with no bond
  int settle_thrown = 0;        // discs it threw off the block (removed before the cut)
  double settle_kinetic = 0;    // kinetic energy left at its end [J]
  double x_entry = 0;           // the block's free left face [m]
  std::vector<double> maps_at;  // penetrations of the crack maps [m]
  double movie_every = 0;       // [m]; 0 for no movie
  double history_every = 0;     // [m]
  double fragments_every = 0;   // [m]; 0 for no fragment checks during the cut
  double window_size = 0;       // side of the tip window [m]; 0 for the whole block
};
CutSetup cut_setup(const Config& cfg);

// The block (specimen discs, bonds), its fixed walls and the pick, ready to step.
Model build_cut_model(const Config& cfg, CutSetup& setup, const RunOptions& opt);

// Penetration after the pick has travelled `travel` metres.
double cut_penetration(const CutSetup& s, double travel);

Schema cut_schema();

// The default pick speed, and the fastest without a resolved effect on the 2 mm cut's peak
// force and crack count against the paper's 1 m/min (8 seeds: +10 % [-2.7, +26] and +4.8 %
// [-15, +32]); its mean cutting force is already 43 % [13, 81] high, and 0.1 m/s is the
// speed that mean needs (docs/findings/accuracy.md).
constexpr double kQuasiStaticSpeed = 0.5;  // [m/s]

}  // namespace rockcut
