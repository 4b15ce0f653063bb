// rockcut: walls as line cells.
#include "io/wall_outline.hpp"

#include <algorithm>
#include <cmath>

namespace rockcut {
namespace {

// Lines per arc: 64 per full turn, at least 4; a function of the span alone.
int arc_lines(const Wall& w) {
  const double turns = std::fabs(w.a1 - w.a0) / (2.0 * M_PI);
  return std::max(4, int(std::ceil(64.0 * turns)));
}

}  // namespace

WallOutline wall_outline_layout(const std::vector<Wall>& walls) {
  WallOutline o;
  for (const Wall& w : walls) {
    const int lines = w.shape == WallShape::kArc ? arc_lines(w) : 1;
    for (int k = 0; k < lines; ++k) {
      o.connectivity.push_back(int64_t(o.nodes) + k);
      o.connectivity.push_back(int64_t(o.nodes) + k + 1);
      o.group.push_back(w.group);
    }
    o.nodes += size_t(lines) + 1;
  }
  return o;
}

std::vector<double> wall_outline_nodes(const std::vector<Wall>& walls) {
  std::vector<double> xy;
  for (const Wall& w : walls) {
    if (w.shape != WallShape::kArc) {
      xy.insert(xy.end(), {w.ax, w.ay, w.bx, w.by});
      continue;
    }
    const int lines = arc_lines(w);
    for (int k = 0; k <= lines; ++k) {
      const double a = w.a0 + (w.a1 - w.a0) * k / lines;
      xy.push_back(w.cx + w.rho * std::cos(a));
      xy.push_back(w.cy + w.rho * std::sin(a));
    }
  }
  return xy;
}

}  // namespace rockcut
