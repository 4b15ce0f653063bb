// rockcut kernels: closest points on rigid walls (segments and circular arcs).
#pragma once
#include <cmath>

namespace rockcut::kernels {

// Where on a wall the closest point lies: inside, or at one of its two ends.
enum WallPart : int { kInterior = 0, kEndA = 1, kEndB = 2 };

struct Closest {
  double qx, qy;  // closest point on the wall
  double d2;      // squared distance from the query point
  int part;       // WallPart
};

// Closest point on the segment a-b to p.
static inline Closest closest_on_segment(double px, double py, double ax, double ay, double bx,
                                         double by) {
  const double ex = bx - ax, ey = by - ay;
  const double len2 = ex * ex + ey * ey;
  double s = len2 > 0.0 ? ((px - ax) * ex + (py - ay) * ey) / len2 : 0.0;
  int part = kInterior;
  if (s <= 0.0) {
    s = 0.0;
    part = kEndA;
  }
  if (s >= 1.0) {
    s = 1.0;
    part = kEndB;
  }
  const double qx = ax + s * ex, qy = ay + s * ey;
  return {qx, qy, (px - qx) * (px - qx) + (py - qy) * (py - qy), part};
}

// Angle a mapped into [a0, a0 + 2 pi).
static inline double wrap_from(double a, double a0) {
  const double two_pi = 6.283185307179586;
  double d = std::fmod(a - a0, two_pi);
  if (d < 0.0) d += two_pi;
  return a0 + d;
}

// Closest point on the arc centred at c, radius rho, counter-clockwise from a0 to a1.
static inline Closest closest_on_arc(double px, double py, double cx, double cy, double rho,
                                     double a0, double a1) {
  const double dx = px - cx, dy = py - cy;
  const double ang = wrap_from(std::atan2(dy, dx), a0);
  if (ang <= a1) {
    const double d = std::sqrt(dx * dx + dy * dy);
    const double ux = d > 0.0 ? dx / d : std::cos(a0), uy = d > 0.0 ? dy / d : std::sin(a0);
    const double qx = cx + rho * ux, qy = cy + rho * uy;
    return {qx, qy, (px - qx) * (px - qx) + (py - qy) * (py - qy), kInterior};
  }
  const double qax = cx + rho * std::cos(a0), qay = cy + rho * std::sin(a0);
  const double qbx = cx + rho * std::cos(a1), qby = cy + rho * std::sin(a1);
  const double da = (px - qax) * (px - qax) + (py - qay) * (py - qay);
  const double db = (px - qbx) * (px - qbx) + (py - qby) * (py - qby);
  if (da <= db) return {qax, qay, da, kEndA};
  return {qbx, qby, db, kEndB};
}

}  // namespace rockcut::kernels
