// rockcut: the results of a finished cut (docs/dev/model.md, "Results of a cut"): crack
// counts, crushing zone, radial cracks, cut area, chip length, specific energy.
// Pure functions of the final state.
#pragma once
#include <cstdint>
#include <limits>
#include <nlohmann/json.hpp>
#include <vector>

#include "analysis/fragments.hpp"
#include "engine/state.hpp"
#include "setup/pick.hpp"

namespace rockcut {

// Cutting force against penetration, one sample per entry: [m], [N].
struct ForceHistory {
  std::vector<double> penetration;
  std::vector<double> fc;
};

// Lengths given as 0 take the default in terms of the mean disc diameter D of
// the state (documented per field).
struct CutAnalysisParams {
  double damage_fraction = 0.5;  // lost share of its initial bonds that marks a disc damaged
  double seed_distance = 0;  // zone clusters need a disc surface this close to the tip [m]; 0: 3 D
  double touch_tolerance = 0;         // gap under which two damaged discs touch [m]; 0: 0.1 D
  double link_distance = 0;           // cracks closer than this are one chain [m]; 0: 1.5 D
  double radial_min_length = 0;       // a radial chain reaches this far beyond the zone [m]; 0: 3 D
  bool final_crack_positions = true;  // crack point from the discs' final positions, not the log's
  double porosity = 0;                // specimen porosity, for the bulk cut area
  bool bulk_area_for_energy = false;  // specific energies over the bulk instead of the solid area
  double cut_depth = 0.015;           // h [m]
  double thickness = 1.0;             // t [m]
  double max_penetration =
      std::numeric_limits<double>::infinity();  // later cracks/forces ignored [m]
  // The work when the caller summed it step by step [J] (the cut driver does); < 0 takes
  // the trapezoid integral of the force history over penetration.
  double work = -1;
};

// SI units throughout; to_json converts to the mm-based report keys.
struct CutAnalysis {
  int tensile = 0, shear = 0;       // cracks up to max_penetration
  std::vector<Fragment> fragments;  // as find_fragments numbered them
  double main_chip_length = 0;      // Feret length of fragment 1 [m]; 0 if none
  double crushed_area = 0;          // discs labelled crushed [m^2]
  std::vector<uint8_t> in_zone;     // per disc: part of the crushing zone
  int zone_discs = 0;
  double zone_area = 0;       // sum of the zone's disc areas [m^2]
  double zone_hull_area = 0;  // hull of zone centres dilated by their mean radius [m^2]
  int crack_chains = 0;       // chains of cracks outside the zone
  int radial_cracks = 0;      // chains that leave the zone (definition in the docs)
  int radial_branches = 0;    // their branches beyond link_distance from the zone
  double cut_area = 0;        // S: fragments + crushed, solid area [m^2]
  // The chip outlined by the crack network (analysis/outlined_chip.hpp), detached or not:
  // its largest fragment and how many there are.
  bool outlined_done = false;  // computed (the boundary was given)
  Fragment outlined_chip;      // discs = 0 if the cracks outline none
  int outlined_fragments = 0;
  double cut_area_bulk = 0;   // S / (1 - porosity) [m^2]
  double work = 0;            // integral of F_c over penetration [J]
  double travel = 0;          // penetration range of the force history [m]
  double mean_force = 0;      // work / travel [N]
  double se_crack_proxy = 0;  // n / S, cracks per mm^2 (the paper's E / E0)
  double se_work = 0;         // work / (S t) [J/m^3]
  double se_force = 0;        // mean_force / (h t) [J/m^3]
  bool bulk_area_for_energy = false;
  double link_distance = 0, radial_min_length = 0, seed_distance = 0,
         touch_tolerance = 0;  // used [m]
};

// Analyses the final state. initial_bonds as for find_fragments; tip is the
// pick's tip reference point (pick_tip_point) at the end of the cut. Crack
// disc indices must refer to the final state's discs. Throws
// std::runtime_error on mismatched sizes, bad indices or bad parameters.
// With boundary (as for find_fragments), also the outlined chip, sealed at half the
// link distance.
CutAnalysis analyse_cut(const ParticleState& p, const BondState& bonds,
                        const std::vector<CrackEvent>& cracks, const FragmentResult& frags,
                        const std::vector<uint32_t>& initial_bonds, PickPoint tip,
                        const ForceHistory& force, const CutAnalysisParams& cp = {},
                        const std::vector<uint8_t>* boundary = nullptr);

// Mean disc diameter [m] (0 for no discs): the unit of the analysis' default lengths.
double mean_diameter(const ParticleState& p);

// Integral of fc over penetration by the trapezoid rule, over the samples with
// 0 <= penetration <= max_penetration [J]; also returns the range covered.
double cutting_work(const ForceHistory& force, double max_penetration, double* travel = nullptr);

// Report keys as documented in docs/dev/model.md; NaN (no force data, zero
// area) is written as null.
nlohmann::json to_json(const CutAnalysis& a);

}  // namespace rockcut
