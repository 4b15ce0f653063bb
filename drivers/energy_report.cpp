// rockcut: the energy budget in history rows and summaries.
#include "drivers/energy_report.hpp"

#include <cmath>

namespace rockcut {
namespace {

double dissipated(const EnergyLedger& e) {
  return e.friction + e.local_damping + e.viscous + e.bond_break;
}

}  // namespace

std::vector<std::string> EnergyReport::columns() {
  return {"boundary_work_J", "body_work_J",     "strain_contacts_J",       "strain_bonds_J",
          "strain_walls_J",  "slip_J",          "local_damping_J",         "dashpot_J",
          "bond_break_J",    "balance_error_J", "balance_error_over_input"};
}

void EnergyReport::take_reference(const Model& m) {
  have_ref_ = true;
  ref_step_ = m.step;
  ref_ = stored_energy(m);
  ledger_ref_ = m.energy;
}

double EnergyReport::input_since_ref(const Model& m) const {
  if (!have_ref_) return 0.0;
  return (m.energy.boundary_work - ledger_ref_.boundary_work) +
         (m.energy.body_work - ledger_ref_.body_work);
}

double EnergyReport::balance(const Model& m, const StoredEnergy& now) const {
  if (!have_ref_) return 0.0;
  return input_since_ref(m) - (now.total() - ref_.total()) -
         (dissipated(m.energy) - dissipated(ledger_ref_));
}

EnergyLedger EnergyReport::since_ref(const Model& m) const {
  if (!have_ref_) return {};  // before the first step: nothing counted yet
  const EnergyLedger& e = m.energy;
  const EnergyLedger& r = ledger_ref_;
  return {
      e.boundary_work - r.boundary_work, e.body_work - r.body_work, e.friction - r.friction,
      e.local_damping - r.local_damping, e.viscous - r.viscous,     e.bond_break - r.bond_break};
}

std::vector<double> EnergyReport::row(const Model& m) const {
  const StoredEnergy s = stored_energy(m);
  const EnergyLedger e = since_ref(m);
  const double b = balance(m, s), in = input_since_ref(m);
  return {e.boundary_work,
          e.body_work,
          s.strain_contacts,
          s.strain_bonds,
          s.strain_walls,
          e.friction,
          e.local_damping,
          e.viscous,
          e.bond_break,
          b,
          in != 0.0 ? b / std::fabs(in) : 0.0};
}

nlohmann::json EnergyReport::summary(const Model& m) const {
  const StoredEnergy s = stored_energy(m);
  const EnergyLedger e = since_ref(m);
  const double b = balance(m, s), in = input_since_ref(m);
  return {
      {"boundary_work_J", e.boundary_work},
      {"body_work_J", e.body_work},
      {"kinetic_translation_J", s.kinetic_translation},
      {"kinetic_rotation_J", s.kinetic_rotation},
      {"strain_contacts_J", s.strain_contacts},
      {"strain_bonds_J", s.strain_bonds},
      {"strain_walls_J", s.strain_walls},
      {"slip_J", e.friction},
      {"local_damping_J", e.local_damping},
      {"dashpot_J", e.viscous},
      {"bond_break_J", e.bond_break},
      {"stored_at_reference_J", ref_.total()},
      {"reference_step", ref_step_},
      {"balance_error_J", b},
      {"balance_error_over_input",
       in != 0.0 ? nlohmann::json(b / std::fabs(in)) : nlohmann::json()},
      {"balance_error_over_boundary_work",
       e.boundary_work != 0.0 ? nlohmann::json(b / std::fabs(e.boundary_work)) : nlohmann::json()},
      {"definitions",
       {{"balance_error_J",
         "(boundary + body work) - change of stored energy - (slip + local damping + "
         "dashpot + bond break); every work and dissipation here is counted from the end "
         "of the reference step, the run's first (no force holds an initial overlap's "
         "strain energy before it)"},
        {"pfc_names",
         "boundary work E_bound (energy-boundary), body work E_body (energy-body), kinetic "
         "E_k (energy-kinetic), strain E_c (energy-strain) and E_pb (energy-pbstrain), "
         "slip E_f (energy-slip), local damping E_damp, dashpot (energy-dashpot)"}}}};
}

nlohmann::json EnergyReport::to_json() const {
  const StoredEnergy& r = ref_;
  const EnergyLedger& l = ledger_ref_;
  return {{"have_ref", have_ref_},
          {"ref_step", ref_step_},
          {"stored",
           {r.kinetic_translation, r.kinetic_rotation, r.strain_contacts, r.strain_bonds,
            r.strain_walls}},
          {"ledger",
           {l.boundary_work, l.body_work, l.friction, l.local_damping, l.viscous, l.bond_break}}};
}

void EnergyReport::from_json(const nlohmann::json& j) {
  have_ref_ = j.at("have_ref");
  ref_step_ = j.at("ref_step");
  const auto s = j.at("stored").get<std::vector<double>>();
  const auto l = j.at("ledger").get<std::vector<double>>();
  ref_ = {s.at(0), s.at(1), s.at(2), s.at(3), s.at(4)};
  ledger_ref_ = {l.at(0), l.at(1), l.at(2), l.at(3), l.at(4), l.at(5)};
}

}  // namespace rockcut
