// rockcut: tests of the cut analysis on a hand-made square lattice with a
// crushed block at the tip, one radial crack, a short crack, a far crack
// cluster and a chip at the free corner.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "analysis/cut_analysis.hpp"

using namespace rockcut;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kS = 1e-3;    // lattice spacing [m]
constexpr double kR = 0.5e-3;  // disc radius [m]
constexpr int kNx = 30, kNy = 20;

uint32_t at(int i, int j) { return static_cast<uint32_t>(j * kNx + i); }

struct Lattice {
  ParticleState p;
  BondState b;
  std::vector<CrackEvent> cracks;
  std::vector<uint32_t> initial;
  std::vector<uint8_t> boundary;

  Lattice() {
    for (int j = 0; j < kNy; ++j)
      for (int i = 0; i < kNx; ++i)
        p.x.push_back(i * kS), p.y.push_back(-j * kS), p.r.push_back(kR);
    for (int j = 0; j < kNy; ++j)
      for (int i = 0; i < kNx; ++i) {
        if (i + 1 < kNx) add(at(i, j), at(i + 1, j));
        if (j + 1 < kNy) add(at(i, j), at(i, j + 1));
      }
    initial = bonds_per_disc(b, p.size(), false);
    boundary.assign(p.size(), 0);
    for (int i = 0; i < kNx; ++i) boundary[at(i, kNy - 1)] = 1;  // bottom wall
    for (int j = 0; j < kNy; ++j) boundary[at(kNx - 1, j)] = 1;  // far-side wall
  }
  void add(uint32_t i, uint32_t j) { b.i.push_back(i), b.j.push_back(j), b.intact.push_back(1); }
  // Breaks the bond between two lattice sites and logs the crack.
  void crack(int i1, int j1, int i2, int j2, CrackType type, double pen = 1e-3) {
    const uint32_t u = at(i1, j1), v = at(i2, j2);
    for (size_t k = 0; k < b.size(); ++k)
      if ((b.i[k] == u && b.j[k] == v) || (b.i[k] == v && b.j[k] == u)) {
        if (!b.intact[k]) return;
        b.intact[k] = 0;
        CrackEvent c{};
        c.x = 0.5 * (p.x[u] + p.x[v]), c.y = 0.5 * (p.y[u] + p.y[v]);
        c.type = type, c.i = u, c.j = v, c.penetration = pen, c.length = 2 * kR;
        cracks.push_back(c);
        return;
      }
    FAIL() << "no bond between (" << i1 << "," << j1 << ") and (" << i2 << "," << j2 << ")";
  }
  void isolate(int i, int j, CrackType type) {
    crack(i, j, i + 1, j, type), crack(i, j, i - 1, j, type);
    crack(i, j, i, j + 1, type), crack(i, j, i, j - 1, type);
  }
};

// The scene of the tests below; the pick tip sits on disc (10, 5).
struct Cut {
  Lattice L;
  int zone_cracks = 0;
  Cut() {
    for (int i = 9; i <= 11; ++i)
      for (int j = 4; j <= 6; ++j)
        L.isolate(i, j, CrackType::kShear);  // 3x3 crushed block: 24 cracks
    zone_cracks = static_cast<int>(L.cracks.size());
    for (int i = 12; i <= 17; ++i)
      L.crack(i, 5, i, 6, CrackType::kTensile, 1.5e-3);  // radial, 6 cracks
    L.crack(8, 5, 8, 6, CrackType::kShear),
        L.crack(7, 5, 7, 6, CrackType::kShear);  // short, 2 cracks
    L.isolate(25, 15, CrackType::kTensile);      // far, 4 cracks
    // Chip: discs i = 0..2, j = 0..1 at the free top-left corner: 5 cracks.
    L.crack(2, 0, 3, 0, CrackType::kTensile), L.crack(2, 1, 3, 1, CrackType::kTensile);
    for (int i = 0; i <= 2; ++i) L.crack(i, 1, i, 2, CrackType::kTensile);
  }
};

CutAnalysisParams params() {
  CutAnalysisParams cp;
  cp.damage_fraction = 0.6;  // a disc that lost 2 of 4 bonds is not damaged
  return cp;
}

ForceHistory ramp() {
  // F_c = 1000 (1 + x / 2 mm) N over 0..2 mm: W = 3 J, mean 1500 N.
  ForceHistory f;
  for (int k = 0; k <= 4; ++k) {
    const double x = 0.5e-3 * k;
    f.penetration.push_back(x);
    f.fc.push_back(1000.0 * (1.0 + x / 2e-3));
  }
  return f;
}

}  // namespace

TEST(CutAnalysis, FragmentsOfTheLattice) {
  const Cut c;
  const FragmentResult f = find_fragments(c.L.p, c.L.b, c.L.boundary, c.L.initial);
  ASSERT_EQ(f.fragments.size(), 1u);
  EXPECT_EQ(f.fragments[0].discs, 6);
  EXPECT_EQ(f.crushed_discs, 10);
  EXPECT_NEAR(f.fragments[0].feret, std::sqrt(5.0) * kS + 2 * kR, 1e-15);
}

TEST(CutAnalysis, ZoneRadialCracksAreaAndEnergy) {
  const Cut c;
  const FragmentResult f = find_fragments(c.L.p, c.L.b, c.L.boundary, c.L.initial);
  const PickPoint tip{10 * kS, -5 * kS};
  const CutAnalysis a =
      analyse_cut(c.L.p, c.L.b, c.L.cracks, f, c.L.initial, tip, ramp(), params());
  EXPECT_EQ(a.tensile, 6 + 4 + 5);
  EXPECT_EQ(a.shear, c.zone_cracks + 2);
  // Zone: exactly the 3x3 block (the far isolated disc is damaged but not connected).
  EXPECT_EQ(a.zone_discs, 9);
  for (int j = 4; j <= 6; ++j) EXPECT_TRUE(a.in_zone[at(10, j)]);
  EXPECT_FALSE(a.in_zone[at(25, 15)]);
  const double disc = kPi * kR * kR;
  EXPECT_NEAR(a.zone_area, 9 * disc, 1e-18);
  // Hull of centres: 2 mm square, dilated by r: 4 + 8 * 0.5 + pi/4 mm^2.
  EXPECT_NEAR(a.zone_hull_area, (4.0 + 4.0 + kPi * 0.25) * 1e-6, 1e-15);
  // Chains outside the zone: radial, short, far, chip; only the first is radial.
  EXPECT_EQ(a.crack_chains, 4);
  EXPECT_EQ(a.radial_cracks, 1);
  EXPECT_EQ(a.radial_branches, 1);
  // Cut area: 6 chip + 10 crushed discs.
  EXPECT_NEAR(a.cut_area, 16 * disc, 1e-18);
  EXPECT_NEAR(a.main_chip_length, std::sqrt(5.0) * kS + 2 * kR, 1e-15);
  // Specific energy three ways.
  const double n = static_cast<double>(c.L.cracks.size());
  EXPECT_NEAR(a.se_crack_proxy, n / (16 * disc * 1e6), 1e-12);
  EXPECT_NEAR(a.work, 3.0, 1e-12);
  EXPECT_NEAR(a.mean_force, 1500.0, 1e-9);
  EXPECT_NEAR(a.se_work, 3.0 / (16 * disc * 1.0), 1e-6);
  EXPECT_NEAR(a.se_force, 1500.0 / 0.015, 1e-6);
}

TEST(CutAnalysis, RadialNeedsLengthBeyondZone) {
  const Cut c;
  const FragmentResult f = find_fragments(c.L.p, c.L.b, c.L.boundary, c.L.initial);
  CutAnalysisParams cp = params();
  cp.radial_min_length = 6e-3;  // the radial chain reaches 5.52 mm beyond the zone
  CutAnalysis a =
      analyse_cut(c.L.p, c.L.b, c.L.cracks, f, c.L.initial, {10 * kS, -5 * kS}, ramp(), cp);
  EXPECT_EQ(a.radial_cracks, 0);
  cp.radial_min_length = 1.5e-3;  // now the short chain (1.56 mm) counts too
  a = analyse_cut(c.L.p, c.L.b, c.L.cracks, f, c.L.initial, {10 * kS, -5 * kS}, ramp(), cp);
  EXPECT_EQ(a.radial_cracks, 2);
}

// Two cracks leave the crushed block, one along x, one down; two ring cracks just
// outside the block join them into one chain. Lattice D = 1 mm: link 1.5 mm, reach 3 mm.
TEST(CutAnalysis, RingJoinsTwoRadialCracksIntoOneChainOfTwoBranches) {
  for (bool ring : {false, true}) {
    Lattice L;
    for (int i = 9; i <= 11; ++i)
      for (int j = 4; j <= 6; ++j) L.isolate(i, j, CrackType::kShear);
    for (int i = 12; i <= 17; ++i)
      L.crack(i, 5, i, 6, CrackType::kTensile);  // along x, y = -5.5 mm
    for (int j = 7; j <= 12; ++j) L.crack(10, j, 11, j, CrackType::kTensile);  // down, x = 10.5 mm
    // At (12, -6.5) and (11.5, -7) mm, 0.62 mm from the block: each within 1.5 mm of its
    // neighbour, so the two cracks above become one chain.
    if (ring)
      L.crack(12, 6, 12, 7, CrackType::kTensile), L.crack(11, 7, 12, 7, CrackType::kTensile);
    const FragmentResult f = find_fragments(L.p, L.b, L.boundary, L.initial);
    CutAnalysisParams cp;
    cp.damage_fraction = 0.8;  // the ring's discs lose 3 of 4 bonds: not damaged
    const CutAnalysis a =
        analyse_cut(L.p, L.b, L.cracks, f, L.initial, {10 * kS, -5 * kS}, ramp(), cp);
    ASSERT_EQ(a.zone_discs, 9) << "ring " << ring;
    EXPECT_EQ(a.radial_cracks, ring ? 1 : 2);
    EXPECT_EQ(a.radial_branches, 2) << "ring " << ring;
    EXPECT_EQ(to_json(a)["radial_branches"].get<int>(), 2);
  }
}

// A branch counts only where it reaches radial_min_length beyond the zone: a stub that
// reaches 1.56 mm beyond it (the (13, -5.5) mm crack alone, past the ring) does not.
TEST(CutAnalysis, BranchesNeedTheReach) {
  Lattice L;
  for (int i = 9; i <= 11; ++i)
    for (int j = 4; j <= 6; ++j) L.isolate(i, j, CrackType::kShear);
  for (int i = 12; i <= 13; ++i) L.crack(i, 5, i, 6, CrackType::kTensile);   // stub: 1.56 mm out
  for (int j = 7; j <= 12; ++j) L.crack(10, j, 11, j, CrackType::kTensile);  // down: 5.52 mm out
  L.crack(12, 6, 12, 7, CrackType::kTensile), L.crack(11, 7, 12, 7, CrackType::kTensile);
  const FragmentResult f = find_fragments(L.p, L.b, L.boundary, L.initial);
  CutAnalysisParams cp;
  cp.damage_fraction = 0.8;
  CutAnalysis a = analyse_cut(L.p, L.b, L.cracks, f, L.initial, {10 * kS, -5 * kS}, ramp(), cp);
  EXPECT_EQ(a.radial_cracks, 1);
  EXPECT_EQ(a.radial_branches, 1);
  cp.radial_min_length = 1.5e-3;  // now the stub reaches far enough
  a = analyse_cut(L.p, L.b, L.cracks, f, L.initial, {10 * kS, -5 * kS}, ramp(), cp);
  EXPECT_EQ(a.radial_branches, 2);
}

TEST(CutAnalysis, TipFarFromDamageGivesNoZone) {
  const Cut c;
  const FragmentResult f = find_fragments(c.L.p, c.L.b, c.L.boundary, c.L.initial);
  const CutAnalysis a =
      analyse_cut(c.L.p, c.L.b, c.L.cracks, f, c.L.initial, {0.0, -18e-3}, ramp(), params());
  EXPECT_EQ(a.zone_discs, 0);
  EXPECT_EQ(a.radial_cracks, 0);
}

TEST(CutAnalysis, MaxPenetrationFiltersCracksAndForce) {
  const Cut c;
  const FragmentResult f = find_fragments(c.L.p, c.L.b, c.L.boundary, c.L.initial);
  CutAnalysisParams cp = params();
  cp.max_penetration = 1e-3;  // the radial cracks came at 1.5 mm
  const CutAnalysis a =
      analyse_cut(c.L.p, c.L.b, c.L.cracks, f, c.L.initial, {10 * kS, -5 * kS}, ramp(), cp);
  EXPECT_EQ(a.tensile, 4 + 5);
  EXPECT_EQ(a.radial_cracks, 0);
  // Integral of 1000 (1 + x/2mm) over 0..1 mm = 1 + 0.25 J.
  EXPECT_NEAR(a.work, 1.25, 1e-12);
  EXPECT_NEAR(a.travel, 1e-3, 1e-18);
}

TEST(CutAnalysis, BulkAreaAndJson) {
  const Cut c;
  const FragmentResult f = find_fragments(c.L.p, c.L.b, c.L.boundary, c.L.initial);
  CutAnalysisParams cp = params();
  cp.porosity = 0.2;
  cp.bulk_area_for_energy = true;
  const CutAnalysis a =
      analyse_cut(c.L.p, c.L.b, c.L.cracks, f, c.L.initial, {10 * kS, -5 * kS}, ramp(), cp);
  EXPECT_NEAR(a.cut_area_bulk, a.cut_area / 0.8, 1e-18);
  EXPECT_NEAR(a.se_work, 3.0 / a.cut_area_bulk, 1e-6);
  const nlohmann::json j = to_json(a);
  EXPECT_EQ(j["cracks"]["tensile"].get<int>(), 15);
  EXPECT_EQ(j["cracks"]["shear"].get<int>(), c.zone_cracks + 2);
  ASSERT_EQ(j["fragments"].size(), 1u);
  EXPECT_EQ(j["fragments"][0]["discs"].get<int>(), 6);
  EXPECT_NEAR(j["fragments"][0]["area_mm2"].get<double>(), 6 * kPi * 0.25, 1e-12);
  EXPECT_NEAR(j["fragments"][0]["centroid_mm"][0].get<double>(), 1.0, 1e-12);
  EXPECT_NEAR(j["fragments"][0]["centroid_mm"][1].get<double>(), -0.5, 1e-12);
  EXPECT_NEAR(j["main_chip_length_mm"].get<double>(), std::sqrt(5.0) + 1.0, 1e-12);
  EXPECT_NEAR(j["crushed_area_mm2"].get<double>(), 10 * kPi * 0.25, 1e-12);
  EXPECT_NEAR(j["crushing_zone_area_mm2"].get<double>(), 9 * kPi * 0.25, 1e-12);
  EXPECT_EQ(j["radial_cracks"].get<int>(), 1);
  EXPECT_NEAR(j["cut_area_mm2"].get<double>(), 16 * kPi * 0.25, 1e-12);
  EXPECT_NEAR(j["specific_energy"]["force_over_section_MJ_per_m3"].get<double>(), 0.1, 1e-12);
  EXPECT_TRUE(j["specific_energy"].contains("crack_proxy_per_mm2"));
  EXPECT_TRUE(j["specific_energy"].contains("work_MJ_per_m3"));
  EXPECT_EQ(j["specific_energy"]["area_basis"].get<std::string>(), "bulk");
}

TEST(CutAnalysis, NoForceDataGivesNull) {
  const Cut c;
  const FragmentResult f = find_fragments(c.L.p, c.L.b, c.L.boundary, c.L.initial);
  const CutAnalysis a =
      analyse_cut(c.L.p, c.L.b, c.L.cracks, f, c.L.initial, {10 * kS, -5 * kS}, {}, params());
  const nlohmann::json j = to_json(a);
  EXPECT_TRUE(j["specific_energy"]["work_MJ_per_m3"].is_null());
  EXPECT_TRUE(j["specific_energy"]["force_over_section_MJ_per_m3"].is_null());
  EXPECT_FALSE(j["specific_energy"]["crack_proxy_per_mm2"].is_null());
}

TEST(CutAnalysis, BadInputThrows) {
  Cut c;
  const FragmentResult f = find_fragments(c.L.p, c.L.b, c.L.boundary, c.L.initial);
  ForceHistory bad = ramp();
  bad.fc.pop_back();
  EXPECT_THROW(analyse_cut(c.L.p, c.L.b, c.L.cracks, f, c.L.initial, {0, 0}, bad, params()),
               std::runtime_error);
  bad = ramp();
  std::swap(bad.penetration[1], bad.penetration[2]);
  EXPECT_THROW(cutting_work(bad, 1.0), std::runtime_error);
  CutAnalysisParams cp = params();
  cp.porosity = 1.0;
  EXPECT_THROW(analyse_cut(c.L.p, c.L.b, c.L.cracks, f, c.L.initial, {0, 0}, ramp(), cp),
               std::runtime_error);
  c.L.cracks.back().j = 100000;
  EXPECT_THROW(analyse_cut(c.L.p, c.L.b, c.L.cracks, f, c.L.initial, {0, 0}, ramp(), params()),
               std::runtime_error);
}
