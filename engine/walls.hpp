// rockcut: rigid walls (segments and circular arcs) with prescribed motion.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace rockcut {

enum class WallShape : uint8_t { kSegment = 0, kArc = 1 };

// One rigid wall. Segments run from (ax, ay) to (bx, by). Arcs are centred at
// (cx, cy) with radius rho and span the counter-clockwise angles [a0, a1] (rad).
// A wall moves with velocity (vx, vy) plus rotation omega about (px, py).
struct Wall {
  WallShape shape = WallShape::kSegment;
  double ax = 0, ay = 0, bx = 0, by = 0;
  double cx = 0, cy = 0, rho = 0, a0 = 0, a1 = 0;
  double vx = 0, vy = 0, omega = 0, px = 0, py = 0;
  double kn = 0, ks = 0;  // wall stiffness [N/m], combined in series with the disc's
  double mu = 0;          // friction coefficient
  int group = 0;          // index into WallSet::group_names
};

// All walls of a scene, and the force and moment summed per group each step.
struct WallSet {
  std::vector<Wall> walls;
  std::vector<std::string> group_names;
  // Force of the particles on each group [N] and moment about the group's
  // reference point [N m], refreshed every step.
  std::vector<double> group_fx, group_fy, group_m;
  std::vector<double> group_refx, group_refy;

  int group(const std::string& name);  // index of a named group, created if new
  bool empty() const { return walls.empty(); }
  // Moves every wall by its velocity over dt.
  void advance(double dt);
};

}  // namespace rockcut
