// rockcut: regular lattices.
#include "setup/lattice.hpp"

#include <cmath>
#include <random>

#include "setup/specimen.hpp"

namespace rockcut {

std::vector<double> lattice_centres(const LatticeSpec& s, uint64_t seed) {
  std::mt19937_64 rng(seed);
  const double dy = s.hex ? 0.5 * std::sqrt(3.0) * s.spacing : s.spacing;
  std::vector<double> xy;
  xy.reserve(2 * size_t(std::max(0, s.nx)) * size_t(std::max(0, s.ny)));
  for (int row = 0; row < s.ny; ++row)
    for (int col = 0; col < s.nx; ++col) {
      double x = s.x0 + s.spacing * col + (s.hex && row % 2 ? 0.5 * s.spacing : 0.0);
      double y = s.y0 + dy * row;
      if (s.jitter > 0) {
        x += s.jitter * s.spacing * (2.0 * uniform01(rng()) - 1.0);
        y += s.jitter * s.spacing * (2.0 * uniform01(rng()) - 1.0);
      }
      xy.push_back(x);
      xy.push_back(y);
    }
  return xy;
}

}  // namespace rockcut
