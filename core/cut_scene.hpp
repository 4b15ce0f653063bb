// rockcut: the pick-cutting scene (MODEL.md "Pick and cutting scene", Fig. 5).
#pragma once
#include <string>
#include <vector>

#include "core/config.hpp"
#include "core/material_io.hpp"
#include "core/model.hpp"
#include "core/pick.hpp"
#include "core/scene.hpp"
#include "core/specimen.hpp"

namespace rockcut {

// Everything a cut needs that follows from its scene keys (no state).
struct CutSetup {
  Material mat;
  SpecimenSpec spec;
  CalibrationRecord record;     // the material's calibrated macro properties
  std::string material_path;
  PickParams pick;              // at the start of the cut
  double speed = 0;             // pick speed along +x [m/s]
  double stop_penetration = 0;  // [m]
  double stop_travel = 0;       // [m]; > 0 overrides stop_penetration
  double x_entry = 0;           // the block's free left face [m]
  std::vector<double> maps_at;  // penetrations of the crack maps [m]
  double movie_every = 0;       // [m]; 0 for no movie
  double history_every = 0;     // [m]
  double window_size = 0;       // side of the tip window [m]; 0 for the whole block
};
CutSetup cut_setup(const Config& cfg);

// The block (specimen discs, bonds), its fixed walls and the pick, ready to step.
Model build_cut_model(const Config& cfg, CutSetup& setup, const std::string& out_dir);

// Penetration after the pick has travelled `travel` metres.
double cut_penetration(const CutSetup& s, double travel);

Schema cut_schema();
int run_cut(const Config& cfg, const RunOptions& opt);

// Above this pick speed the default cut's peak force rises by more than ~15% over
// the slowest pick measured (0.25 m/s: +13% at 0.5, +53% at 1 m/s; docs/cutting.md).
constexpr double kQuasiStaticSpeed = 0.5;  // [m/s]

}  // namespace rockcut
