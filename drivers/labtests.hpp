// rockcut: laboratory tests on bonded-disc specimens, as library functions:
// uniaxial compression (UCS, E, nu) and the Brazilian disc (tensile strength).
#pragma once
#include <cstdint>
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
  int settle_steps = 1500;  // cycles with the platens at rest before loading
  int record_every = 100;   // steps between curve rows
  int64_t max_steps = 2000000;
  double gap_tol = -1.0;  // bond gap tolerance [m]; < 0: the specimen's own
  int threads = 1;        // OpenMP threads (1: the 2 shared cores oversubscribe); 0: leave as is
};

// One row of a stress-strain curve. Compression and expansion positive.
struct UcsRow {
  int64_t step;
  double strain_axial, strain_lateral;  // [-]
  double stress;                        // axial stress [Pa]
  int tensile, shear;                   // cumulative crack counts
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
  size_t discs = 0, bonds = 0;
  int settle_cracks = 0;  // bonds broken while the locked-in forces were released
  int64_t steps = 0;      // loading steps (after the settling)
  double seconds = 0.0;
};

struct BrazilianRow {
  int64_t step;
  double displacement;  // platen approach [m]
  double force;         // platen force per thickness t [N]
  int tensile, shear;
};

struct BrazilianResult {
  std::vector<BrazilianRow> curve;
  double f_max = 0.0;    // [N]
  double sigma_t = 0.0;  // 2 F_max / (pi D t) [Pa]
  int tensile = 0, shear = 0;
  size_t discs = 0, bonds = 0;
  int settle_cracks = 0;
  int64_t steps = 0;
  double seconds = 0.0;
};

// Uniaxial compression of a rectangular specimen between two platens that replace
// the generation box's top and bottom walls (the side walls are removed). Bonds are
// installed with bond_seed. Axial strain from the platen gap, lateral strain from the
// median x of the discs that touched each side wall.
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
