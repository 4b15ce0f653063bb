// rockcut: the chip outlined by the crack network (see outlined_chip.hpp).
#include "analysis/outlined_chip.hpp"

#include <cmath>
#include <unordered_map>

namespace rockcut {
namespace {

// Contact point of discs i and j from their current positions.
void contact_point(const ParticleState& p, uint32_t i, uint32_t j, double& x, double& y) {
  const double s = p.r[i] / (p.r[i] + p.r[j]);
  x = p.x[i] + s * (p.x[j] - p.x[i]);
  y = p.y[i] + s * (p.y[j] - p.y[i]);
}

uint64_t cell_key(int64_t ix, int64_t iy) {
  return (static_cast<uint64_t>(ix) << 32) ^ (static_cast<uint64_t>(iy) & 0xffffffffULL);
}

}  // namespace

BondState sealed_bonds(const ParticleState& p, const BondState& bonds,
                       const std::vector<CrackEvent>& cracks, double seal_radius,
                       double max_penetration) {
  BondState out = bonds;
  if (!(seal_radius > 0.0) || cracks.empty()) return out;
  // Crack points on a grid of cell seal_radius: a bond tests the 3 x 3 cells around it.
  std::unordered_map<uint64_t, std::vector<uint32_t>> grid;
  std::vector<double> cx, cy;
  for (const CrackEvent& c : cracks) {
    if (c.penetration > max_penetration || c.i >= p.size() || c.j >= p.size()) continue;
    double x, y;
    contact_point(p, c.i, c.j, x, y);
    const uint32_t k = static_cast<uint32_t>(cx.size());
    cx.push_back(x), cy.push_back(y);
    grid[cell_key(int64_t(std::floor(x / seal_radius)), int64_t(std::floor(y / seal_radius)))]
        .push_back(k);
  }
  const double r2 = seal_radius * seal_radius;
  for (size_t b = 0; b < bonds.size(); ++b) {
    if (!bonds.intact[b]) continue;
    double x, y;
    contact_point(p, bonds.i[b], bonds.j[b], x, y);
    const int64_t ix = int64_t(std::floor(x / seal_radius)),
                  iy = int64_t(std::floor(y / seal_radius));
    bool near = false;
    for (int64_t dx = -1; dx <= 1 && !near; ++dx)
      for (int64_t dy = -1; dy <= 1 && !near; ++dy) {
        auto it = grid.find(cell_key(ix + dx, iy + dy));
        if (it == grid.end()) continue;
        for (uint32_t k : it->second)
          if ((cx[k] - x) * (cx[k] - x) + (cy[k] - y) * (cy[k] - y) < r2) {
            near = true;
            break;
          }
      }
    if (near) out.intact[b] = 0;
  }
  return out;
}

FragmentResult outlined_fragments(const ParticleState& p, const BondState& bonds,
                                  const std::vector<CrackEvent>& cracks,
                                  const std::vector<uint8_t>& boundary,
                                  const std::vector<uint32_t>& initial_bonds, double seal_radius,
                                  double max_penetration) {
  const BondState sealed = sealed_bonds(p, bonds, cracks, seal_radius, max_penetration);
  return find_fragments(p, sealed, boundary, initial_bonds);
}

}  // namespace rockcut
