// rockcut: pick outline (docs/dev/model.md, "Pick outline"; the paper's Fig. 5).
// Construction: the tip arc's lowest point is pinned at (tip_x, -h); its centre
// is r above it; the flank lines are tangent to the arc, so the (virtual) apex
// lies on the axis r / sin(theta/2) ahead of the centre.
#include "setup/pick.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace rockcut {
namespace {

constexpr double kPi = 3.14159265358979323846;

[[noreturn]] void bad(const char* key, double value, const char* why) {
  std::ostringstream s;
  s << "pick: " << key << " = " << value << " " << why;
  throw std::runtime_error(s.str());
}

PickPoint add(PickPoint p, double s, double ux, double uy) { return {p.x + s * ux, p.y + s * uy}; }

// Largest x of segment pq restricted to ylo <= y <= yhi; -inf if outside.
double clip_max_x(PickPoint p, PickPoint q, double ylo, double yhi) {
  double best = -std::numeric_limits<double>::infinity();
  auto inside = [&](PickPoint a) { return a.y >= ylo && a.y <= yhi; };
  if (inside(p)) best = std::max(best, p.x);
  if (inside(q)) best = std::max(best, q.x);
  for (double yc : {ylo, yhi}) {
    if ((p.y - yc) * (q.y - yc) < 0.0) {
      const double s = (yc - p.y) / (q.y - p.y);
      best = std::max(best, p.x + s * (q.x - p.x));
    }
  }
  return best;
}

// True when angle a lies on the counter-clockwise span [a0, a1].
bool in_span(double a, double a0, double a1) {
  double t = std::fmod(a - a0, 2.0 * kPi);
  if (t < 0) t += 2.0 * kPi;
  return t <= (a1 - a0) + 1e-15;
}

}  // namespace

PickGeometry pick_geometry(const PickParams& pp) {
  const double th = pp.cone_angle, phi = pp.attack_angle, r = pp.corner_radius;
  if (!(th > 0.0 && th < kPi)) bad("cone_angle", th, "rad is outside (0, pi)");
  const double half = 0.5 * th;
  if (!(phi - half >= 0.0))
    bad("attack_angle", phi, "rad gives a negative clearance (needs attack_angle >= cone_angle/2)");
  if (!(phi + half < kPi))
    bad("attack_angle", phi,
        "rad turns the front flank downward (needs attack_angle + cone_angle/2 < pi)");
  if (!(pp.shank_diameter > 0.0)) bad("shank_diameter", pp.shank_diameter, "m must be > 0");
  if (!(pp.shank_length > 0.0)) bad("shank_length", pp.shank_length, "m must be > 0");
  if (!(pp.cut_depth > 0.0)) bad("cut_depth", pp.cut_depth, "m must be > 0");
  if (!std::isfinite(pp.tip_x)) bad("tip_x", pp.tip_x, "m is not finite");
  // The tangent points must lie before the heels: r / tan(half) < d / (2 sin(half)).
  if (!(r >= 0.0 && r < pp.shank_diameter / (2.0 * std::cos(half))))
    bad("corner_radius", r, "m is negative or too large for the shank diameter");

  PickGeometry g;
  g.clearance = phi - half;
  g.rake = 0.5 * kPi - phi - half;
  const double bx = -std::cos(phi), by = std::sin(phi);  // axis, tip to shank
  const double ulx = -std::cos(g.clearance),
               uly = std::sin(g.clearance);                      // lower flank, apex to heel
  const double ufx = -std::sin(g.rake), ufy = std::cos(g.rake);  // front flank, apex to heel
  const double nlx = -std::sin(g.clearance),
               nly = -std::cos(g.clearance);                    // lower flank outward normal
  const double nfx = std::cos(g.rake), nfy = std::sin(g.rake);  // front flank outward normal

  g.lowest = {pp.tip_x, -pp.cut_depth};
  g.centre = {pp.tip_x, -pp.cut_depth + r};
  g.apex = add(g.centre, -r / std::sin(half), bx, by);
  g.lower_tangent = add(g.centre, r, nlx, nly);
  g.front_tangent = add(g.centre, r, nfx, nfy);
  g.flank_length = pp.shank_diameter / (2.0 * std::sin(half));
  g.lower_heel = add(g.apex, g.flank_length, ulx, uly);
  g.front_heel = add(g.apex, g.flank_length, ufx, ufy);
  g.lower_back = add(g.lower_heel, pp.shank_length, bx, by);
  g.front_back = add(g.front_heel, pp.shank_length, bx, by);
  g.arc_a0 = -0.5 * kPi - g.clearance;
  g.arc_a1 = g.rake;
  return g;
}

std::vector<Wall> make_pick(const PickParams& pp, int group) {
  const PickGeometry g = pick_geometry(pp);
  std::vector<Wall> walls;
  auto base = [&]() {
    Wall w;
    w.kn = pp.kn;
    w.ks = pp.ks;
    w.mu = pp.mu;
    w.group = group;
    w.px = g.lowest.x;
    w.py = g.lowest.y;
    return w;
  };
  auto segment = [&](PickPoint a, PickPoint b) {
    Wall w = base();
    w.shape = WallShape::kSegment;
    w.ax = a.x, w.ay = a.y, w.bx = b.x, w.by = b.y;
    walls.push_back(w);
  };
  if (pp.corner_radius > 0.0) {
    Wall w = base();
    w.shape = WallShape::kArc;
    w.cx = g.centre.x, w.cy = g.centre.y, w.rho = pp.corner_radius;
    w.a0 = g.arc_a0, w.a1 = g.arc_a1;
    walls.push_back(w);
  }
  segment(g.front_tangent, g.front_heel);
  segment(g.front_heel, g.front_back);
  segment(g.front_back, g.lower_back);
  segment(g.lower_back, g.lower_heel);
  segment(g.lower_heel, g.lower_tangent);
  return walls;
}

std::vector<PickPoint> pick_outline(const PickParams& pp, int arc_segments) {
  const PickGeometry g = pick_geometry(pp);
  std::vector<PickPoint> out;
  if (pp.corner_radius > 0.0) {
    const int n = std::max(1, arc_segments);
    out.push_back(g.lower_tangent);
    for (int k = 1; k < n; ++k) {
      const double a = g.arc_a0 + (g.arc_a1 - g.arc_a0) * k / n;
      out.push_back(add(g.centre, pp.corner_radius, std::cos(a), std::sin(a)));
    }
    out.push_back(g.front_tangent);
  } else {
    out.push_back(g.apex);
  }
  out.push_back(g.front_heel);
  out.push_back(g.front_back);
  out.push_back(g.lower_back);
  out.push_back(g.lower_heel);
  return out;
}

PickPoint pick_tip_point(const PickParams& pp, double travel) {
  return {pp.tip_x + travel, -pp.cut_depth};
}

double pick_leading_x(const PickParams& pp) {
  const PickGeometry g = pick_geometry(pp);
  const double ylo = -pp.cut_depth, yhi = 0.0;
  double best = clip_max_x(g.front_tangent, g.front_heel, ylo, yhi);
  best = std::max(best, clip_max_x(g.front_heel, g.front_back, ylo, yhi));
  best = std::max(best, clip_max_x(g.front_back, g.lower_back, ylo, yhi));
  best = std::max(best, clip_max_x(g.lower_back, g.lower_heel, ylo, yhi));
  best = std::max(best, clip_max_x(g.lower_heel, g.lower_tangent, ylo, yhi));
  const double r = pp.corner_radius;
  if (r > 0.0) {
    // Candidates on the arc: its foremost point, its ends, and where it crosses y = 0.
    std::vector<double> angles = {0.0, g.arc_a0, g.arc_a1};
    const double s = -g.centre.y / r;
    if (std::abs(s) <= 1.0) {
      angles.push_back(std::asin(s));
      angles.push_back(kPi - std::asin(s));
    }
    for (double a : angles) {
      const double x = g.centre.x + r * std::cos(a), y = g.centre.y + r * std::sin(a);
      if (in_span(a, g.arc_a0, g.arc_a1) && y >= ylo - 1e-15 && y <= yhi) best = std::max(best, x);
    }
  }
  return best;
}

double pick_penetration(const PickParams& pp, double x_entry, double travel) {
  const double to_contact = x_entry - pick_leading_x(pp);
  return std::max(0.0, travel - to_contact);
}

}  // namespace rockcut
