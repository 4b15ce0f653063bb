// rockcut: the three stages of a cut (the paper's section on crack evolution, Figs. 5-7)
// read off the cut as it runs: (1) first microcracks ahead of the tip, (2) a crushing zone
// with radial cracks, (3) a main crack from the crushing zone to the free surface that
// outlines a chip, with the force falling as it runs. The run samples the state at each
// fragment check; the summary's `stages` block says at what penetration each stage first
// held, or that it did not. Definitions in docs/dev/model.md.
#pragma once
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "analysis/cut_analysis.hpp"
#include "analysis/fragments.hpp"
#include "engine/state.hpp"
#include "setup/pick.hpp"

namespace rockcut {

// One look at the live state; SI units.
struct StageSample {
  double penetration = 0;  // [m]
  int zone_discs = 0;
  double zone_area = 0;  // crushing zone [m^2]
  int radial_cracks = 0;
  double chip_length = 0;  // Feret length of the largest outlined fragment that reaches from
                           // the crushing zone to the top surface [m]; 0: none yet
  double chip_area = 0;    // [m^2]
};

// The crushing zone and radial cracks of analyse_cut (default parameters) on the current
// state, and the outlined fragments (analysis/outlined_chip.hpp) of which one is the chip if
// a disc of it reaches the top surface (y + r >= -D/2, the top being y = 0) and it is
// tied to the zone through discs off the rock body, joined along every bond, broken or
// not (the bond list keeps broken bonds). tip is
// the pick's tip point now. zone_so_far (per disc; empty at the first call) gathers the
// zone over the calls: a crushed disc stays crushed when the tip has moved on or the
// disc has been pushed out of touch, so the chip's tie to the zone is read from it.
StageSample sample_stages(const ParticleState& p, const BondState& bonds,
                          const std::vector<CrackEvent>& cracks, const FragmentResult& frags,
                          const std::vector<uint32_t>& initial_bonds,
                          const std::vector<uint8_t>& boundary, PickPoint tip, double penetration,
                          std::vector<uint8_t>& zone_so_far);

// Per outlined fragment k >= 1 of o (index 0 unused): is it tied to the zone (in_zone, per
// disc) through discs off the rock body? Such discs (fragments, crushed) are joined along
// every bond, broken or not; a fragment is tied when its group holds a zone disc. Throws
// std::runtime_error when in_zone and o.id differ in size.
std::vector<char> fragments_tied_to_zone(const BondState& bonds, const FragmentResult& o,
                                         const std::vector<uint8_t>& in_zone);

// Rows of StageSample as stored in a run's state and in chip_history.csv (mm units).
std::vector<double> stage_row(const StageSample& s);
std::vector<std::string> stage_row_names();

struct StageParams {
  int first_cracks = 10;         // how many of the first cracks stage 1 looks at
  double near_tip = 0;           // "ahead of the tip": within this of the tip point [m]; 0: h / 2
  double force_window = 2.5e-4;  // penetration window before and after the chip for the force [m]
};

// The `stages` block of summary.json from the samples (stage_row rows), the crack log,
// the force history (penetration [m], F_c [N]) and the tip point at the end of the cut
// (the tip at an earlier penetration q is that point moved back by pen_end - q along x;
// its depth is the cut depth h).
nlohmann::json stages_summary(const std::vector<std::vector<double>>& rows,
                              const std::vector<CrackEvent>& cracks, const ForceHistory& force,
                              PickPoint tip_end, double pen_end, const StageParams& sp = {});

// One line for the console: each stage and when it first held.
std::string stages_line(const nlohmann::json& stages, double pen_end);

}  // namespace rockcut
