// rockcut: immutable parameters of a run (materials, integration settings).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "engine/state.hpp"

namespace rockcut {

// Micro parameters of one material (PFC's ball and contact properties).
// Stiffnesses are per particle; a contact combines two in series (docs/dev/model.md).
struct Material {
  std::string name = "default";
  double density = 2700.0;  // [kg/m^3]
  double kn = 1e9;          // particle normal stiffness [N/m]
  double ks = 4e8;          // particle shear stiffness [N/m]
  double mu = 0.5;          // friction coefficient
  BondModel bond = BondModel::kNone;
  // Contact bond strengths [N] (normal = tensile), drawn from truncated normals.
  double tn_mean = 0, tn_std = 0, ts_mean = 0, ts_std = 0;
  // Parallel bond: radius multiplier, stiffness per area [Pa/m], strengths [Pa].
  double pb_lambda = 1.0, pb_kn = 0, pb_ks = 0;
  double pb_tn_mean = 0, pb_tn_std = 0, pb_ts_mean = 0, pb_ts_std = 0;
};

enum class DampingKind : uint8_t { kLocal = 0, kViscous = 1, kNone = 2 };

// Integration and search settings.
struct SimParams {
  double thickness = 1.0;  // disc thickness t [m]
  DampingKind damping = DampingKind::kLocal;
  double local_damping = 0.7;  // PFC's alpha
  double viscous_beta = 0.0;   // fraction of critical damping per contact
  double gx = 0.0, gy = 0.0;   // gravity [m/s^2]
  double dt_safety = 0.8;      // fraction of the critical step estimate
  double dt_user = 0.0;        // fixed step [s]; 0 for automatic
  int dt_every = 50;           // steps between timestep re-estimates
  double skin_fraction = 0.2;  // neighbour skin as a fraction of the largest radius
  int guard_every = 100;       // steps between stability checks
  double guard_overlap = 0.5;  // largest overlap allowed, fraction of the smaller radius
  int threads = 0;             // 0: OpenMP default
  bool energy = false;         // keep the energy ledger (engine/energy.hpp)
};

struct Params {
  SimParams sim;
  std::vector<Material> materials;
};

}  // namespace rockcut
