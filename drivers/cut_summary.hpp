// rockcut: the summary of a finished cut: the paper's results and their definitions
// (docs/dev/model.md), beside the paper's own numbers.
#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "drivers/cut_scene.hpp"

namespace rockcut {

// Column names of history.csv.
std::vector<std::string> cut_history_names();

// summary.json of a cut: the base summary, forces, cracks, fragments, chips, crushing
// zone, stages, specific energies and analytical estimates. st is the driver's state
// (CutState::to_json); wall_s the run's wall time [s].
nlohmann::json cut_summary(const Config& cfg, const CutSetup& s, Model& m, const nlohmann::json& st,
                           double wall_s);

}  // namespace rockcut
