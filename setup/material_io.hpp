// rockcut: material files (TOML). Keys carry their units; see docs/user/calibration.md.
//
//   name = "rock5"
//   density_kg_m3 = 2700.0
//   kn_N_per_m = 8.0e10          # particle normal stiffness
//   kn_over_ks = 2.5             # particle stiffness ratio
//   friction = 0.5
//   bond = "contact"             # "contact", "parallel" or "none"
//   tn_mean_N, tn_std_N, ts_mean_N, ts_std_N     # contact bond strengths [N]
//   pb_lambda, pb_kn_Pa_per_m, pb_ks_Pa_per_m, pb_tn_mean_Pa, pb_tn_std_Pa,
//   pb_ts_mean_Pa, pb_ts_std_Pa                  # parallel bond (optional)
//   [specimen]    rmin_mm, rmax_mm, porosity, width_mm, height_mm, brazilian_diameter_mm,
//                 generation_kn_N_per_m (default kGenerationKn)
//   [calibration] achieved values, for the record (CalibrationRecord)
#pragma once
#include <string>

#include "engine/params.hpp"
#include "setup/specimen.hpp"

namespace rockcut {

// Target and achieved macro properties of a calibrated material.
struct CalibrationRecord {
  bool present = false;
  double target_ucs_MPa = 0, target_tensile_MPa = 0, target_E_GPa = 0, target_poisson = 0;
  double ucs_MPa = 0, ucs_spread_MPa = 0, tensile_MPa = 0, tensile_spread_MPa = 0;
  double E_GPa = 0, E_spread_GPa = 0, poisson = 0, poisson_spread = 0;
  int seeds = 0, iterations = 0;
  double seconds = 0, platen_speed_m_per_s = 0;
};

// Reads a material file. An unknown key, a wrong type or an out-of-range value throws
// std::runtime_error naming the file, the key and the value. spec_out (if given)
// receives the [specimen] radii and porosity; record_out the [calibration] table.
// The file is read as scene files are (a regular file of at most 1 MiB, the same TOML
// guard: io/config.hpp); a folder or a device is refused by name.
Material load_material(const std::string& path, SpecimenSpec* spec_out = nullptr,
                       CalibrationRecord* record_out = nullptr);
// The same from the file's text; path names it in messages.
Material parse_material(const std::string& text, const std::string& path,
                        SpecimenSpec* spec_out = nullptr, CalibrationRecord* record_out = nullptr);

// Writes a material file that load_material reads back to the same values.
void save_material(const std::string& path, const Material& mat, const SpecimenSpec& spec,
                   const CalibrationRecord* record = nullptr);

// Path of the material file "<name>.toml": ./materials, then $ROCKCUT_MATERIALS,
// then the source tree's materials/. Throws naming the places searched.
std::string find_material(const std::string& name);

}  // namespace rockcut
