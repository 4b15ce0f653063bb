// rockcut: tests of fragment labelling and chip geometry on hand-made states.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include "analysis/fragments.hpp"

using namespace rockcut;

namespace {

constexpr double kPi = 3.14159265358979323846;

void put(ParticleState& p, double x, double y, double r) {
  p.x.push_back(x), p.y.push_back(y), p.r.push_back(r);
}

void bond(BondState& b, uint32_t i, uint32_t j, bool intact = true) {
  b.i.push_back(i), b.j.push_back(j), b.intact.push_back(intact ? 1 : 0);
}

// Three bonded groups and loose discs:
//  0-1-2-3 chain, disc 0 on the boundary          -> body
//  4-5-6 triangle                                 -> fragment 1
//  7-8 pair                                        -> fragment 2
//  9 had a bond (broken)                           -> crushed
//  10 never bonded                                 -> unbonded
//  11 never bonded, on the boundary                -> body
struct Scene {
  ParticleState p;
  BondState b;
  std::vector<uint8_t> boundary;
  std::vector<uint32_t> initial;
};

Scene three_groups() {
  Scene s;
  const double r = 0.5e-3;
  for (int k = 0; k < 4; ++k) put(s.p, k * 1e-3, -10e-3, r);
  put(s.p, 0.0, 0.0, r), put(s.p, 1e-3, 0.0, r), put(s.p, 0.5e-3, std::sqrt(0.75) * 1e-3, r);
  put(s.p, 5e-3, 0.0, r), put(s.p, 6e-3, 0.0, r);
  put(s.p, 9e-3, 0.0, r);
  put(s.p, 12e-3, 0.0, r);
  put(s.p, 0.0, -12e-3, r);
  bond(s.b, 0, 1), bond(s.b, 1, 2), bond(s.b, 2, 3);
  bond(s.b, 4, 5), bond(s.b, 5, 6), bond(s.b, 4, 6);
  bond(s.b, 7, 8);
  bond(s.b, 8, 9, false);
  bond(s.b, 3, 4, false);
  s.boundary.assign(s.p.size(), 0);
  s.boundary[0] = 1, s.boundary[11] = 1;
  s.initial = bonds_per_disc(s.b, s.p.size(), false);
  return s;
}

double brute_feret(const std::vector<double>& x, const std::vector<double>& y,
                   const std::vector<double>& r) {
  double best = 0;
  for (size_t i = 0; i < x.size(); ++i)
    for (size_t j = i; j < x.size(); ++j)
      best = std::max(best, std::hypot(x[i] - x[j], y[i] - y[j]) + r[i] + r[j]);
  return best;
}

}  // namespace

TEST(Fragments, LabelsBodyChipsCrushedAndLoose) {
  const Scene s = three_groups();
  const FragmentResult f = find_fragments(s.p, s.b, s.boundary, s.initial);
  const std::vector<int> want = {0, 0, 0, 0, 1, 1, 1, 2, 2, kCrushed, kUnbonded, kRockBody};
  EXPECT_EQ(f.id, want);
  ASSERT_EQ(f.fragments.size(), 2u);
  EXPECT_EQ(f.fragments[0].discs, 3);
  EXPECT_EQ(f.fragments[1].discs, 2);
  EXPECT_EQ(f.body_discs, 5);
  EXPECT_EQ(f.crushed_discs, 1);
  const double a = kPi * 0.25e-6;
  EXPECT_NEAR(f.crushed_area, a, 1e-20);
  EXPECT_NEAR(f.fragments[0].area, 3 * a, 1e-20);
  // Equal discs: the centroid is the mean centre.
  EXPECT_NEAR(f.fragments[0].cx, 0.5e-3, 1e-15);
  EXPECT_NEAR(f.fragments[0].cy, std::sqrt(0.75) * 1e-3 / 3, 1e-15);
  // Triangle of unit side with r = 0.5: Feret = 1 + 2 * 0.5 mm; pair at 1 mm: 2 mm.
  EXPECT_NEAR(f.fragments[0].feret, 2e-3, 1e-15);
  EXPECT_NEAR(f.fragments[1].feret, 2e-3, 1e-15);
}

TEST(Fragments, MinDiscsTurnsSmallClustersIntoCrushed) {
  const Scene s = three_groups();
  FragmentParams fp;
  fp.min_discs = 3;
  const FragmentResult f = find_fragments(s.p, s.b, s.boundary, s.initial, fp);
  EXPECT_EQ(f.fragments.size(), 1u);
  EXPECT_EQ(f.id[7], kCrushed);
  EXPECT_EQ(f.id[8], kCrushed);
  EXPECT_EQ(f.crushed_discs, 3);
}

TEST(Fragments, BoundaryClusterIsTheBody) {
  Scene s = three_groups();
  s.boundary.assign(s.p.size(), 0);
  s.boundary[5] = 1;  // now the triangle holds the boundary disc
  const FragmentResult f = find_fragments(s.p, s.b, s.boundary, s.initial);
  EXPECT_EQ(f.id[4], kRockBody);
  EXPECT_EQ(f.id[6], kRockBody);
  // The chain 0-3, being larger, becomes fragment 1; the pair fragment 2.
  EXPECT_EQ(f.id[0], 1);
  EXPECT_EQ(f.id[7], 2);
  EXPECT_EQ(f.fragments[0].discs, 4);
  EXPECT_NEAR(f.fragments[0].feret, 4e-3, 1e-15);
}

TEST(Fragments, DeterministicUnderBondOrder) {
  const Scene s = three_groups();
  const FragmentResult ref = find_fragments(s.p, s.b, s.boundary, s.initial);
  std::mt19937 rng(7);
  for (int trial = 0; trial < 5; ++trial) {
    std::vector<size_t> perm(s.b.size());
    for (size_t k = 0; k < perm.size(); ++k) perm[k] = k;
    std::shuffle(perm.begin(), perm.end(), rng);
    BondState b;
    for (size_t k : perm) bond(b, s.b.j[k], s.b.i[k], s.b.intact[k]);  // also swap ends
    EXPECT_EQ(find_fragments(s.p, b, s.boundary, s.initial).id, ref.id);
  }
}

TEST(Fragments, EqualChipsTieBreakOnFirstDisc) {
  ParticleState p;
  BondState b;
  put(p, 10e-3, 0, 1e-3), put(p, 12e-3, 0, 1e-3);  // pair A: discs 0, 1
  put(p, 0, 0, 1e-3), put(p, 2e-3, 0, 1e-3);       // pair B: discs 2, 3
  bond(b, 2, 3), bond(b, 0, 1);
  const std::vector<uint8_t> boundary(4, 0);
  const FragmentResult f = find_fragments(p, b, boundary, bonds_per_disc(b, 4, false));
  EXPECT_EQ(f.id, (std::vector<int>{1, 1, 2, 2}));
  EXPECT_EQ(f.fragments[0].first_disc, 0u);
}

TEST(Fragments, AreaWeightedCentroid) {
  ParticleState p;
  BondState b;
  put(p, 0, 0, 1e-3), put(p, 3e-3, 0, 2e-3);
  bond(b, 0, 1);
  const FragmentResult f = find_fragments(p, b, {0, 0}, {1, 1});
  ASSERT_EQ(f.fragments.size(), 1u);
  EXPECT_NEAR(f.fragments[0].cx, 3e-3 * 4.0 / 5.0, 1e-15);  // weights 1 : 4
  EXPECT_NEAR(f.fragments[0].feret, 3e-3 + 3e-3, 1e-15);
}

TEST(Fragments, FeretExactKnownAndAgainstBruteForce) {
  // (0,0) r=1 and (3,4) r=2: 5 + 1 + 2.
  EXPECT_NEAR(feret_diameter({0, 3}, {0, 4}, {1, 2}), 8.0, 1e-14);
  // A big disc inside the hull of small ones can still set the Feret length.
  EXPECT_NEAR(feret_diameter({0, 1, 0, 1, 0.5}, {0, 0, 1, 1, 0.5}, {0.1, 0.1, 0.1, 0.1, 3.0}), 6.0,
              1e-14);
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> pos(-10e-3, 10e-3), rad(0.2e-3, 0.6e-3);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<double> x, y, r;
    const int n = 50 + 20 * trial;
    for (int k = 0; k < n; ++k)
      x.push_back(pos(rng)), y.push_back(pos(rng) * 0.5), r.push_back(rad(rng));
    EXPECT_DOUBLE_EQ(feret_diameter(x, y, r), brute_feret(x, y, r)) << "trial " << trial;
  }
  // Collinear centres.
  EXPECT_NEAR(feret_diameter({0, 1, 2}, {0, 0, 0}, {0.5, 2.0, 0.5}), 4.0, 1e-14);
}

TEST(Fragments, HullAndPolygon) {
  const std::vector<double> x = {0, 1, 1, 0, 0.5, 0.5}, y = {0, 0, 1, 1, 0.5, 0};
  const auto h = convex_hull(x, y);
  EXPECT_EQ(h.size(), 4u);  // interior and edge-collinear points dropped
  EXPECT_NEAR(polygon_area(x, y, h), 1.0, 1e-15);
  EXPECT_NEAR(polygon_perimeter(x, y, h), 4.0, 1e-15);
}

TEST(Fragments, TouchingWalls) {
  ParticleState p;
  put(p, 0.0, 1.0e-3, 1e-3), put(p, 0.0, 3e-3, 1e-3), put(p, 5e-3, 1e-3, 1e-3);
  WallSet ws;
  Wall w;
  w.ax = -1e-3, w.ay = 0, w.bx = 1e-3, w.by = 0, w.group = 1;
  ws.walls.push_back(w);
  w.ax = 100, w.bx = 101, w.group = 2;  // far away, other group
  ws.walls.push_back(w);
  EXPECT_EQ(discs_touching_walls(p, ws, {1}, 1e-9), (std::vector<uint8_t>{1, 0, 0}));
}

TEST(Fragments, BadInputThrows) {
  Scene s = three_groups();
  s.b.i.push_back(0), s.b.j.push_back(99), s.b.intact.push_back(1);
  EXPECT_THROW(find_fragments(s.p, s.b, s.boundary, s.initial), std::runtime_error);
  s = three_groups();
  s.boundary.pop_back();
  EXPECT_THROW(find_fragments(s.p, s.b, s.boundary, s.initial), std::runtime_error);
}
