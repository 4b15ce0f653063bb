// rockcut: wall groups and prescribed wall motion.
#include "engine/walls.hpp"

#include <cmath>

namespace rockcut {

int WallSet::group(const std::string& name) {
  for (size_t g = 0; g < group_names.size(); ++g)
    if (group_names[g] == name) return static_cast<int>(g);
  group_names.push_back(name);
  for (auto* v : {&group_fx, &group_fy, &group_m, &group_refx, &group_refy}) v->push_back(0.0);
  return static_cast<int>(group_names.size() - 1);
}

void WallSet::advance(double dt) {
  for (Wall& wl : walls) {
    const double dx = wl.vx * dt, dy = wl.vy * dt;
    if (wl.omega != 0.0) {
      // Rigid rotation about the pivot, then translation.
      const double c = std::cos(wl.omega * dt), s = std::sin(wl.omega * dt);
      auto rot = [&](double& px, double& py) {
        const double rx = px - wl.px, ry = py - wl.py;
        px = wl.px + c * rx - s * ry;
        py = wl.py + s * rx + c * ry;
      };
      rot(wl.ax, wl.ay);
      rot(wl.bx, wl.by);
      rot(wl.cx, wl.cy);
      wl.a0 += wl.omega * dt;
      wl.a1 += wl.omega * dt;
    }
    wl.ax += dx;
    wl.ay += dy;
    wl.bx += dx;
    wl.by += dy;
    wl.cx += dx;
    wl.cy += dy;
    wl.px += dx;
    wl.py += dy;
  }
  for (size_t g = 0; g < group_names.size(); ++g) {
    // The group's reference point follows its first wall's translation.
    for (const Wall& wl : walls)
      if (wl.group == static_cast<int>(g)) {
        group_refx[g] += wl.vx * dt;
        group_refy[g] += wl.vy * dt;
        break;
      }
  }
}

}  // namespace rockcut
