// rockcut: tests of the pick outline (Fig. 5 geometry) and analytical force models.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "analysis/analytical.hpp"
#include "kernels/wall_geometry.hpp"
#include "setup/pick.hpp"

using namespace rockcut;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

PickParams paper_pick(double r) {
  PickParams pp;
  pp.corner_radius = r;
  pp.tip_x = 0.0123;
  return pp;
}

// Walls in make_pick order: [arc,] front flank, front shank, back, lower shank, lower flank.
struct Parts {
  const Wall* arc = nullptr;
  const Wall *front, *front_shank, *back, *lower_shank, *lower;
};
Parts parts(const std::vector<Wall>& w) {
  const size_t o = w.front().shape == WallShape::kArc ? 1 : 0;
  EXPECT_EQ(w.size(), 5 + o);
  return {o ? &w[0] : nullptr, &w[o], &w[o + 1], &w[o + 2], &w[o + 3], &w[o + 4]};
}

double seg_angle(const Wall& s) { return std::atan2(s.by - s.ay, s.bx - s.ax); }

// Distance from (px, py) to the infinite line through segment s.
double line_distance(const Wall& s, double px, double py) {
  const double ex = s.bx - s.ax, ey = s.by - s.ay;
  return std::abs(ex * (py - s.ay) - ey * (px - s.ax)) / std::hypot(ex, ey);
}

}  // namespace

TEST(Pick, FlankAnglesGiveClearanceAndRake) {
  for (double r : {0.0, 0.001, 0.003}) {
    const auto w = make_pick(paper_pick(r), 2);
    const Parts p = parts(w);
    // Lower flank runs heel -> tip, forward and down by the clearance.
    EXPECT_NEAR(-seg_angle(*p.lower), 2.5 * kDeg, 1e-12);
    // Front flank runs tip -> heel, up and back: its angle with the vertical is the rake.
    EXPECT_NEAR(seg_angle(*p.front) - 0.5 * kPi, 12.5 * kDeg, 1e-12);
    // Included angle between the flanks is theta; the axis bisects it at phi.
    const double lower_back = seg_angle(*p.lower) + kPi;  // direction tip -> heel
    EXPECT_NEAR(lower_back - seg_angle(*p.front), 75.0 * kDeg, 1e-12);
    EXPECT_NEAR(0.5 * (lower_back + seg_angle(*p.front)), kPi - 40.0 * kDeg, 1e-12);
  }
  const PickGeometry g = pick_geometry(paper_pick(0.0));
  EXPECT_NEAR(g.clearance, 2.5 * kDeg, 1e-15);
  EXPECT_NEAR(g.rake, 12.5 * kDeg, 1e-15);
}

TEST(Pick, ArcIsTangentToBothFlanks) {
  for (double r : {0.001, 0.002, 0.003}) {
    const auto w = make_pick(paper_pick(r), 0);
    const Parts p = parts(w);
    ASSERT_NE(p.arc, nullptr);
    const Wall& a = *p.arc;
    EXPECT_DOUBLE_EQ(a.rho, r);
    EXPECT_NEAR(line_distance(*p.front, a.cx, a.cy), r, 1e-12);
    EXPECT_NEAR(line_distance(*p.lower, a.cx, a.cy), r, 1e-12);
    // Arc ends coincide with the flank segment ends (the tangent points).
    EXPECT_NEAR(a.cx + r * std::cos(a.a0), p.lower->bx, 1e-12);
    EXPECT_NEAR(a.cy + r * std::sin(a.a0), p.lower->by, 1e-12);
    EXPECT_NEAR(a.cx + r * std::cos(a.a1), p.front->ax, 1e-12);
    EXPECT_NEAR(a.cy + r * std::sin(a.a1), p.front->ay, 1e-12);
    // The radius to each tangent point is perpendicular to its flank.
    const double ex = p.front->bx - p.front->ax, ey = p.front->by - p.front->ay;
    EXPECT_NEAR((std::cos(a.a1) * ex + std::sin(a.a1) * ey) / std::hypot(ex, ey), 0.0, 1e-12);
    // Span 180 deg - theta, counter-clockwise.
    EXPECT_NEAR(a.a1 - a.a0, kPi - 75.0 * kDeg, 1e-12);
  }
}

TEST(Pick, LowestPointAtCutDepth) {
  for (double r : {0.0, 0.001, 0.002, 0.003}) {
    const PickParams pp = paper_pick(r);
    const auto outline = pick_outline(pp, 400);
    double ymin = 1e9, xmin_at = 0;
    for (const PickPoint& q : outline)
      if (q.y < ymin) ymin = q.y, xmin_at = q.x;
    EXPECT_GE(ymin, -pp.cut_depth - 1e-15) << "r = " << r;
    EXPECT_LT(ymin, -pp.cut_depth + 1e-7) << "r = " << r;  // chord sampling of the arc
    EXPECT_NEAR(xmin_at, pp.tip_x, 1e-4);
    const PickGeometry g = pick_geometry(pp);
    EXPECT_DOUBLE_EQ(g.lowest.y, -pp.cut_depth);
    EXPECT_DOUBLE_EQ(g.lowest.x, pp.tip_x);
    if (r > 0) {
      EXPECT_NEAR(g.centre.y - r, -pp.cut_depth, 1e-15);
    }
    const PickPoint t = pick_tip_point(pp, 0.004);
    EXPECT_DOUBLE_EQ(t.x, pp.tip_x + 0.004);
    EXPECT_DOUBLE_EQ(t.y, -pp.cut_depth);
  }
}

TEST(Pick, ShankWidthIsDiameter) {
  for (double r : {0.0, 0.002}) {
    const PickParams pp = paper_pick(r);
    const auto w = make_pick(pp, 0);
    const Parts p = parts(w);
    EXPECT_NEAR(seg_angle(*p.front_shank), kPi - 40.0 * kDeg, 1e-12);
    EXPECT_NEAR(seg_angle(*p.lower_shank), -40.0 * kDeg, 1e-12);
    EXPECT_NEAR(line_distance(*p.front_shank, p.lower_shank->ax, p.lower_shank->ay),
                pp.shank_diameter, 1e-12);
    EXPECT_NEAR(line_distance(*p.front_shank, p.lower_shank->bx, p.lower_shank->by),
                pp.shank_diameter, 1e-12);
    EXPECT_NEAR(std::hypot(p.back->bx - p.back->ax, p.back->by - p.back->ay), pp.shank_diameter,
                1e-12);
    EXPECT_NEAR(
        std::hypot(p.front_shank->bx - p.front_shank->ax, p.front_shank->by - p.front_shank->ay),
        pp.shank_length, 1e-12);
  }
}

TEST(Pick, SharpApexHasNoArc) {
  const PickParams pp = paper_pick(0.0);
  const auto w = make_pick(pp, 0);
  for (const Wall& s : w) EXPECT_EQ(s.shape, WallShape::kSegment);
  const Parts p = parts(w);
  EXPECT_DOUBLE_EQ(p.front->ax, pp.tip_x);
  EXPECT_DOUBLE_EQ(p.front->ay, -pp.cut_depth);
  EXPECT_DOUBLE_EQ(p.lower->bx, pp.tip_x);
  EXPECT_DOUBLE_EQ(p.lower->by, -pp.cut_depth);
  EXPECT_EQ(pick_outline(pp).size(), 5u);
}

TEST(Pick, OutlineIsClosedAndCounterClockwise) {
  for (double r : {0.0, 0.003}) {
    const auto w = make_pick(paper_pick(r), 7);
    auto start = [](const Wall& s, double& x, double& y) {
      if (s.shape == WallShape::kArc)
        x = s.cx + s.rho * std::cos(s.a0), y = s.cy + s.rho * std::sin(s.a0);
      else
        x = s.ax, y = s.ay;
    };
    auto end = [](const Wall& s, double& x, double& y) {
      if (s.shape == WallShape::kArc)
        x = s.cx + s.rho * std::cos(s.a1), y = s.cy + s.rho * std::sin(s.a1);
      else
        x = s.bx, y = s.by;
    };
    for (size_t k = 0; k < w.size(); ++k) {
      double ex, ey, sx, sy;
      end(w[k], ex, ey);
      start(w[(k + 1) % w.size()], sx, sy);
      EXPECT_NEAR(ex, sx, 1e-12) << "wall " << k;
      EXPECT_NEAR(ey, sy, 1e-12) << "wall " << k;
      EXPECT_EQ(w[k].group, 7);
      EXPECT_EQ(w[k].vx, 0.0);
    }
    const auto poly = pick_outline(paper_pick(r), 32);
    double area2 = 0;
    for (size_t k = 0; k < poly.size(); ++k) {
      const PickPoint &a = poly[k], &b = poly[(k + 1) % poly.size()];
      area2 += a.x * b.y - b.x * a.y;
    }
    EXPECT_GT(area2, 0.0);  // counter-clockwise
  }
}

TEST(Pick, LeadingPointAndPenetration) {
  const PickParams round = paper_pick(0.002);
  // Positive rake: the foremost point of the arc, r ahead of the lowest point.
  EXPECT_NEAR(pick_leading_x(round), round.tip_x + 0.002, 1e-15);
  const PickParams sharp = paper_pick(0.0);
  EXPECT_NEAR(pick_leading_x(sharp), sharp.tip_x, 1e-15);
  const double x_entry = 0.02;
  const double gap = x_entry - (round.tip_x + 0.002);
  EXPECT_EQ(pick_penetration(round, x_entry, 0.5 * gap), 0.0);
  EXPECT_NEAR(pick_penetration(round, x_entry, gap + 0.0015), 0.0015, 1e-15);
}

// The engine's wall kernels see the outline as intended: a disc centre below
// the tip is nearest to (tip_x, -h), one ahead of it to the arc's foremost point.
TEST(Pick, EngineClosestPointsOnTheOutline) {
  const PickParams pp = paper_pick(0.002);
  const auto w = make_pick(pp, 0);
  auto nearest = [&](double px, double py) {
    kernels::Closest best{0, 0, 1e300, 0};
    for (const Wall& s : w) {
      const kernels::Closest c =
          s.shape == WallShape::kArc
              ? kernels::closest_on_arc(px, py, s.cx, s.cy, s.rho, s.a0, s.a1)
              : kernels::closest_on_segment(px, py, s.ax, s.ay, s.bx, s.by);
      if (c.d2 < best.d2) best = c;
    }
    return best;
  };
  kernels::Closest c = nearest(pp.tip_x, -pp.cut_depth - 0.5e-3);
  EXPECT_NEAR(c.qx, pp.tip_x, 1e-15);
  EXPECT_NEAR(c.qy, -pp.cut_depth, 1e-15);
  EXPECT_NEAR(std::sqrt(c.d2), 0.5e-3, 1e-15);
  c = nearest(pp.tip_x + 0.004, -pp.cut_depth + 0.002);
  EXPECT_NEAR(c.qx, pp.tip_x + 0.002, 1e-15);
  EXPECT_NEAR(std::sqrt(c.d2), 0.002, 1e-15);
}

TEST(Pick, BadParametersNameTheKey) {
  PickParams pp;
  pp.cone_angle = 0.0;
  EXPECT_THROW(make_pick(pp, 0), std::runtime_error);
  pp = PickParams{};
  pp.attack_angle = 30.0 * kDeg;  // below theta/2: negative clearance
  try {
    make_pick(pp, 0);
    FAIL() << "no throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("attack_angle"), std::string::npos) << e.what();
  }
  pp = PickParams{};
  pp.corner_radius = -0.001;
  EXPECT_THROW(make_pick(pp, 0), std::runtime_error);
  pp.corner_radius = 0.02;  // does not fit on the flanks
  EXPECT_THROW(make_pick(pp, 0), std::runtime_error);
}

// Hand-computed for UCS = 100 MPa, sigma_t = 10 MPa, h = 15 mm, theta = 75 deg,
// mu = 0.3, rake 12.5 deg, w = 20 mm (see docs/dev/model.md).
TEST(Analytical, HandComputedValues) {
  const MohrCoulomb mc = mohr_coulomb_from_ucs_tensile(100e6, 10e6);
  EXPECT_NEAR(mc.cohesion, 15811388.300841896, 1e-3);         // sqrt(1e15)/2
  EXPECT_NEAR(mc.friction_angle, 0.9582415884555578, 1e-13);  // asin(90/110)
  // Evans: 16 pi 1e14 2.25e-4 / (1e8 cos^2 37.5 deg) = 11309.73 / 0.629410 N.
  EXPECT_NEAR(evans_force(10e6, 100e6, 0.015, 75 * kDeg), 17968.799561659263, 1e-8);
  const double psi = std::atan(0.3);
  EXPECT_NEAR(goktan_force(10e6, 0.015, 75 * kDeg, psi), 31795.216678706907, 1e-8);
  // Nishimatsu: n = 11.3 - 0.18 * 12.5 = 9.05.
  EXPECT_NEAR(nishimatsu_force(mc.cohesion, 0.015, 0.02, 12.5 * kDeg, mc.friction_angle, psi),
              3824.4564090748822, 1e-8);
  CuttingCase c;
  c.ucs = 100e6, c.sigma_t = 10e6, c.tool_friction = 0.3;
  const ForceEstimates e = cutting_force_estimates(c);
  EXPECT_NEAR(e.evans_per_m, 17968.799561659263 / 0.02, 1e-6);
  EXPECT_NEAR(e.nishimatsu_per_m, 191222.82045374412, 1e-6);
  EXPECT_NEAR(e.goktan, 31795.216678706907, 1e-8);
}

TEST(Analytical, ScalingAndErrors) {
  // Evans and Goktan scale with h^2, Nishimatsu with h.
  EXPECT_NEAR(evans_force(5e6, 50e6, 0.03, 1.0) / evans_force(5e6, 50e6, 0.015, 1.0), 4.0, 1e-12);
  EXPECT_NEAR(goktan_force(5e6, 0.03, 1.0, 0.2) / goktan_force(5e6, 0.015, 1.0, 0.2), 4.0, 1e-12);
  EXPECT_NEAR(nishimatsu_force(1e7, 0.03, 0.02, 0.1, 0.5, 0.2) /
                  nishimatsu_force(1e7, 0.015, 0.02, 0.1, 0.5, 0.2),
              2.0, 1e-12);
  EXPECT_THROW(mohr_coulomb_from_ucs_tensile(10e6, 20e6), std::runtime_error);
  EXPECT_THROW(evans_force(1e6, 0.0, 0.01, 1.0), std::runtime_error);
  EXPECT_THROW(nishimatsu_force(1e7, 0.01, 0.02, 0.0, 0.5 * kPi, 0.0), std::runtime_error);
}
