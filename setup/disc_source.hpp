// rockcut: discs given by the user: a CSV file of named columns, or one frame of a
// results file (results.h5) taken as the initial state of another run.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "engine/state.hpp"

namespace rockcut {

// One disc as a scene gives it. SI units.
struct DiscRecord {
  uint32_t id = 0;
  double x = 0, y = 0, r = 0;    // [m]
  double vx = 0, vy = 0, w = 0;  // [m/s], [rad/s]
  std::string material;          // a material name; empty for the scene's first
  uint8_t fix = kFree;           // Fixity flags
};

// A bond between two discs named by id, with its strengths when the source has them.
struct BondRecord {
  uint32_t a = 0, b = 0;
  double tn = 0, ts = 0;  // [N] or [Pa]; 0 when not given (drawn from the material)
};

// Fixity from text: any of the letters x, y, r ("xy", "xyr"), "all", or "" / "none".
// Throws std::invalid_argument naming what is wrong.
uint8_t parse_fixity(const std::string& text);
std::string fixity_text(uint8_t fix);

// Discs from a CSV file: a header of column names, then one disc a line; '#' starts a
// comment line. Columns: x_m or x_mm, y_m or y_mm, r_m or r_mm (required); id,
// vx_m_s, vy_m_s, spin_rad_s, material, fix (optional; id defaults to the line's
// disc number from 1). Throws std::runtime_error naming the file, line and column.
std::vector<DiscRecord> read_disc_csv(const std::string& path);

// Bonded pairs from a CSV file with columns id_a, id_b and optionally tn, ts.
std::vector<BondRecord> read_bond_csv(const std::string& path);

// One frame of a rockcut results file (frame < 0 counts from the end: -1 is the last).
// Discs removed before that frame are left out; bonds are those intact at the frame.
struct ResultsState {
  std::vector<DiscRecord> discs;
  std::vector<BondRecord> bonds;
  BondModel bond_model = BondModel::kNone;
  int64_t step = 0;
  double time = 0;
  size_t frame = 0;
};
ResultsState read_results_state(const std::string& path, long frame);

}  // namespace rockcut
