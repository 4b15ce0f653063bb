// rockcut: everything a run holds. Params are read-only to the step; the rest
// is state the step changes and a checkpoint saves.
#pragma once
#include <cstdint>
#include <random>
#include <vector>

#include "engine/contacts.hpp"
#include "engine/energy.hpp"
#include "engine/params.hpp"
#include "engine/state.hpp"
#include "engine/walls.hpp"

namespace rockcut {

struct Model {
  Params params;
  ParticleState p;
  BondState bonds;
  ContactList contacts;
  WallSet walls;
  WallContactList wall_contacts;
  std::vector<CrackEvent> cracks;
  int64_t step = 0;
  double time = 0.0;         // [s]
  double dt = 0.0;           // current step [s]
  double dt_critical = 0.0;  // latest critical estimate, before the safety factor [s]
  // Positions at the last pair-list rebuild, for the skin criterion.
  std::vector<double> x_ref, y_ref;
  double wall_travel = 0.0;  // largest wall displacement since the last rebuild [m]
  double skin = 0.0;         // [m]
  bool need_rebuild = true;
  EnergyLedger energy;  // filled while params.sim.energy is on
  std::mt19937_64 rng;
};

}  // namespace rockcut
