// rockcut: the energy budget a scene reports when output.energy is on (docs/user/energy.md):
// the engine's ledger (engine/energy.hpp) under PFC's names, the stored energies, and the
// balance error, as history.csv columns and a summary.json object.
#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "engine/energy.hpp"
#include "engine/model.hpp"

namespace rockcut {

// Works, dissipations and the balance are counted from the end of the first step: a scene
// may start with overlaps whose strain energy no contact force holds yet (forces are
// evaluated by the step); a settled model's earlier flows are left out with them.
class EnergyReport {
 public:
  // Call after every step; the first call takes the reference.
  void after_step(const Model& m) {
    if (!have_ref_) take_reference(m);
  }
  // The history columns (energy terms, then the balance error and its ratio to the work in).
  static std::vector<std::string> columns();
  std::vector<double> row(const Model& m) const;
  nlohmann::json summary(const Model& m) const;
  // The reference, for a checkpoint (a resumed run keeps it).
  nlohmann::json to_json() const;
  void from_json(const nlohmann::json& j);

 private:
  void take_reference(const Model& m);
  double input_since_ref(const Model& m) const;
  double balance(const Model& m, const StoredEnergy& now) const;
  EnergyLedger since_ref(const Model& m) const;
  bool have_ref_ = false;
  int64_t ref_step_ = 0;
  StoredEnergy ref_;
  EnergyLedger ledger_ref_;
};

}  // namespace rockcut
