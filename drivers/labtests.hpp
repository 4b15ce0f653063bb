// rockcut: laboratory tests on bonded-disc specimens, as library functions:
// uniaxial compression (UCS, E, nu) and the Brazilian disc (tensile strength).
#pragma once
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "engine/params.hpp"
#include "setup/specimen.hpp"

namespace rockcut {

struct LabOptions {
  // Speed of each platen toward the other [m/s]; = the lab scenes' default
  // (docs/findings/calibration.md: halving it changes UCS by 1.4 %).
  double platen_speed = 0.1;
  double stop_fraction = 0.7;         // stop when the post-peak stress falls below this x peak
  double max_strain = 0.03;           // hard stop on axial strain (UCS) or D-relative travel
  double stop_stress = 0.0;           // stop when the axial stress reaches this [Pa]; 0: off
  bool unbreakable = false;           // bonds never break (elastic runs)
  double platen_kn_factor = 1.0;      // platen stiffness = factor x particle kn [-]
  double platen_mu = 0.0;             // platen friction (frictionless platens by default)
  double fit_lo = 0.4, fit_hi = 0.6;  // stress window (x peak) of the tangent E fit
  // Window of the nu fit: below the onset of dilatancy (cracking widens the specimen
  // well before the peak, and a tangent at 50 % caught it: nu 0.22-0.40 over seeds).
  double nu_fit_lo = 0.1, nu_fit_hi = 0.5;
  // Cycles of the bonded specimen free of walls before the platens are placed touching
  // its top and bottom, so that loading starts without a preload (the generation box's
  // walls left ~11 MPa on rock 5).
  int settle_steps = 1500;
  int record_every = 100;  // steps between curve rows
  int64_t max_steps = 2000000;
  double gap_tol = -1.0;  // bond gap tolerance [m]; < 0: the specimen's own
  int threads = 1;        // OpenMP threads (1: the 2 shared cores oversubscribe); 0: leave as is
  SimParams sim;          // integration settings (the lab scenes' sim.* keys)
};

// What every lab test reports besides its curve.
struct LabRun {
  size_t discs = 0, bonds = 0;
  int settle_cracks = 0;      // bonds broken by the free settling (dropped from the log)
  int loose_removed = 0;      // unbonded discs past the bonded body, left out (labtests.cpp)
  double settle_kinetic = 0;  // kinetic energy at its end, before velocities were zeroed [J]
  double start_gap = 0;       // platen gap when loading starts [m]
  double initial_load = 0;    // stress (UCS) or force (Brazilian) of the first loading step
  int64_t steps = 0;          // loading steps (after the settling)
  double time = 0, dt = 0;    // simulated time of the loading [s], last timestep [s]
  size_t walls = 0;
  double seconds = 0.0;
  nlohmann::json energy;  // the loading's energy budget (sim.energy on; EnergyReport)
};

// A least-squares fit over the rows of the curve whose stress is in [lo, hi] x peak.
struct FitWindow {
  double lo = 0, hi = 0;                // fractions of the peak
  double stress_lo = 0, stress_hi = 0;  // stresses of the first and last row used [Pa]
  double strain_lo = 0, strain_hi = 0;  // axial strains of those rows
  size_t points = 0;
};

// One row of a stress-strain curve. Compression and expansion positive.
struct UcsRow {
  int64_t step;
  double strain_axial, strain_lateral;  // [-]
  double stress;                        // axial stress [Pa]
  int tensile, shear;                   // cumulative crack counts
  double force_top, force_bottom;       // force on each platen, along y, per thickness t [N]
  std::vector<double> energy;           // EnergyReport::columns() (sim.energy on)
};

struct UcsResult {
  std::vector<UcsRow> curve;
  double ucs = 0.0;  // peak axial stress [Pa]
  double strain_at_peak = 0.0;
  double E = 0.0;   // tangent Young's modulus, fitted in [fit_lo, fit_hi] x peak [Pa]
  double nu = 0.0;  // -d eps_lat / d eps_ax in [nu_fit_lo, nu_fit_hi] x peak
  double sigma_ci =
      0.0;  // crack initiation: stress when cracks first reach 1% of those at peak [Pa]
  int tensile = 0, shear = 0;  // crack counts at the end
  FitWindow E_fit, nu_fit;
  LabRun run;
};

struct BrazilianRow {
  int64_t step;
  double displacement;  // platen approach [m]
  double force;         // platen force per thickness t [N]
  int tensile, shear;
  std::vector<double> energy;  // EnergyReport::columns() (sim.energy on)
};

struct BrazilianResult {
  std::vector<BrazilianRow> curve;
  double f_max = 0.0;    // [N]
  double sigma_t = 0.0;  // 2 F_max / (pi D t) [Pa]
  int tensile = 0, shear = 0;
  LabRun run;
};

// Uniaxial compression of a rectangular specimen: bonds installed with bond_seed, the
// bonded specimen settled free of walls, then two platens placed touching its top and
// bottom. Axial strain from the platen gap, lateral strain from the median x of the
// discs near each side.
UcsResult run_ucs(const Specimen& s, const Material& mat, const LabOptions& o, uint64_t bond_seed);

// Brazilian test of a circular specimen between two flat platens.
BrazilianResult run_brazilian(const Specimen& s, const Material& mat, const LabOptions& o,
                              uint64_t bond_seed);

// CSV of the curves (header line, SI units).
void write_ucs_csv(const UcsResult& r, const std::string& path);
void write_brazilian_csv(const BrazilianResult& r, const std::string& path);

// Least-squares slope of y against x over [first, last) (0 if fewer than 2 points).
double fit_slope(const std::vector<double>& x, const std::vector<double>& y);

}  // namespace rockcut
