// rockcut: discs on a regular lattice (hexagonal or square), optionally jittered.
#pragma once
#include <cstdint>
#include <vector>

namespace rockcut {

struct LatticeSpec {
  bool hex = true;        // rows offset by half a spacing, sqrt(3)/2 spacing apart
  int nx = 0, ny = 0;     // discs per row, rows
  double spacing = 0;     // centre distance of neighbours [m]
  double x0 = 0, y0 = 0;  // centre of the first disc of the first row [m]
  double jitter = 0;      // each centre moved by up to this fraction of the spacing, in x and y
};

// Centres, row by row from the first; jitter drawn with a portable generator seeded by seed.
std::vector<double> lattice_centres(const LatticeSpec& s, uint64_t seed);  // x0, y0, x1, y1, ...

}  // namespace rockcut
