// rockcut: automatic calibration of the contact-bonded disc model to a rock's macro
// properties (UCS, tensile strength, E, nu) by uniaxial and Brazilian lab runs.
//
//   1. elastic stage: unbreakable bonds, loading to a fraction of the target UCS;
//      kn/ks by a secant on nu, kn rescaled by E (E is linear in kn at fixed kn/ks);
//   2. strength stage: ts/tn by a secant on log(UCS / sigma_t) against log(ts/tn),
//      tn rescaled by sigma_t (strengths are linear in the bond strengths), kn
//      corrected by the E of the full test each iteration;
//      every iteration runs every seed (common random numbers); the best iteration
//      (smallest error relative to the done-when tolerances) is kept.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "drivers/labtests.hpp"
#include "setup/material_io.hpp"

namespace rockcut {

struct CalibrationTarget {
  double ucs = 0.0;      // [Pa]
  double tensile = 0.0;  // [Pa]
  double E = 0.0;        // [Pa]
  double nu = 0.0;       // [-]
};

struct CalibrationOptions {
  std::string name = "rock";
  SpecimenSpec ucs_spec;        // rectangle; see calibration_defaults()
  SpecimenSpec brazilian_spec;  // circle
  // Eight: a fit to three seeds fitted those seeds (on new ones sigma_t came out up to 17 %
  // higher; docs/findings/calibration.md, "Held-out seeds").
  std::vector<uint64_t> seeds = {1, 2, 3, 4, 5, 6, 7, 8};
  LabOptions lab;
  double density = 2700.0;               // [kg/m^3]
  double friction = 0.5;                 // Table 1
  double std_over_mean = 0.25;           // strength deviation / mean (Table 1)
  BondModel bond = BondModel::kContact;  // or kParallel (Potyondy & Cundall 2004)
  double pb_lambda = 1.0;                // parallel bond radius multiplier
  double ratio_min = 0.5,
         ratio_max = 4.0;  // bounds on ts/tn (UCS/sigma_t saturates near 6.4 above ~1.7)
  double kn_over_ks_min = 0.5, kn_over_ks_max = 10.0;
  int max_elastic_runs = 5, max_strength_iterations = 8;
  double tol_E = 0.02, tol_nu = 0.01, tol_ucs = 0.03, tol_tensile = 0.05;  // stage exits
  std::string specimen_dir;             // cache generated specimens here if not empty
  double max_discs = kDefaultMaxDiscs;  // refuse specimens estimated above this
  bool verbose = true;                  // progress lines on stderr
  int threads = 1;                      // lab runs side by side (one thread each)
};

// The defaults the shipped materials use: 25 x 50 mm UCS and 40 mm Brazilian discs,
// R in [0.4, 0.6] mm, porosity 0.16.
CalibrationOptions calibration_defaults();

// Mean and spread (max - min) over the verification seeds.
struct Stat {
  double mean = 0.0, spread = 0.0;
};

struct CalibrationResult {
  Material material;
  SpecimenSpec spec;                 // the UCS spec; diameter = the Brazilian one
  Stat ucs, tensile, E, nu;          // achieved [Pa], [Pa], [Pa], [-]
  int lab_runs = 0, iterations = 0;  // all lab runs; strength-stage iterations
  double elastic_E = 0.0;            // E of the last elastic-stage run [Pa]
  int best_iteration = 0;            // the iteration kept (lowest score_of)
  double seconds = 0.0;
  bool met = false;                    // E, UCS within 5%, nu within 0.03, sigma_t within 10%
  std::vector<std::string> log;        // one line per lab run
  std::vector<std::string> specimens;  // specimen reports
};

CalibrationResult calibrate(const CalibrationTarget& target, const CalibrationOptions& opt);

// The [calibration] record of a result, for save_material.
CalibrationRecord calibration_record(const CalibrationResult& r, const CalibrationTarget& t,
                                     const CalibrationOptions& opt);

// Markdown report: target against achieved (mean +- spread), parameters, run log.
void write_calibration_report(const CalibrationResult& r, const CalibrationTarget& t,
                              const CalibrationOptions& opt, const std::string& path);

}  // namespace rockcut
