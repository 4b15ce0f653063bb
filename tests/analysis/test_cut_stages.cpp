// rockcut: the stages of a cut, on a hand-made lattice block (stage samples) and on
// made-up histories (the summary's verdicts).
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "analysis/cut_stages.hpp"
#include "analysis/outlined_chip.hpp"

using namespace rockcut;

namespace {

constexpr double kR = 0.5e-3;
constexpr double kH = 5e-3;  // the tip's depth below the top y = 0

// A hexagonal lattice of touching bonded discs whose top row touches y = 0 and whose left
// face is x = 0; the bottom row and the right column are the fixed boundary.
struct Block {
  ParticleState p;
  BondState b;
  std::vector<CrackEvent> cracks;
  std::vector<uint8_t> boundary;
  std::vector<uint32_t> initial;
};

Block block(int nx, int ny) {
  Block L;
  const double dy = std::sqrt(3.0) * kR;
  for (int row = 0; row < ny; ++row)
    for (int col = 0; col < nx; ++col) {
      L.p.x.push_back(kR + 2 * kR * col + (row % 2 ? kR : 0.0));
      L.p.y.push_back(-kR - dy * (ny - 1 - row));
      L.p.r.push_back(kR);
      L.boundary.push_back(row == 0 || col == nx - 1);
    }
  for (uint32_t i = 0; i < L.p.x.size(); ++i)
    for (uint32_t j = i + 1; j < L.p.x.size(); ++j)
      if (std::hypot(L.p.x[j] - L.p.x[i], L.p.y[j] - L.p.y[i]) <= 2 * kR * 1.001)
        L.b.i.push_back(i), L.b.j.push_back(j), L.b.intact.push_back(1);
  L.initial = bonds_per_disc(L.b, L.p.x.size(), false);
  return L;
}

void crack(Block& L, size_t b) {
  L.b.intact[b] = 0;
  CrackEvent c{};
  c.i = L.b.i[b], c.j = L.b.j[b];
  c.x = 0.5 * (L.p.x[c.i] + L.p.x[c.j]), c.y = 0.5 * (L.p.y[c.i] + L.p.y[c.j]);
  L.cracks.push_back(c);
}

double cross(double ax, double ay, double bx, double by, double px, double py) {
  return (bx - ax) * (py - ay) - (by - ay) * (px - ax);
}

// Breaks every bond whose centre-to-centre segment crosses the segment a-b.
void cut_along(Block& L, double ax, double ay, double bx, double by) {
  for (size_t k = 0; k < L.b.size(); ++k) {
    if (!L.b.intact[k]) continue;
    const uint32_t i = L.b.i[k], j = L.b.j[k];
    const double d1 = cross(ax, ay, bx, by, L.p.x[i], L.p.y[i]);
    const double d2 = cross(ax, ay, bx, by, L.p.x[j], L.p.y[j]);
    const double d3 = cross(L.p.x[i], L.p.y[i], L.p.x[j], L.p.y[j], ax, ay);
    const double d4 = cross(L.p.x[i], L.p.y[i], L.p.x[j], L.p.y[j], bx, by);
    if (d1 * d2 < 0 && d3 * d4 < 0) crack(L, k);
  }
}

// Crushes the rock round the tip (0, -h): every bond of a disc within radius of it breaks.
void crush(Block& L, double radius) {
  for (size_t k = 0; k < L.b.size(); ++k) {
    if (!L.b.intact[k]) continue;
    for (uint32_t i : {L.b.i[k], L.b.j[k]})
      if (std::hypot(L.p.x[i], L.p.y[i] + kH) <= radius) {
        crack(L, k);
        break;
      }
  }
}

StageSample sample(const Block& L, std::vector<uint8_t>& zone, double tip_x = 0.0) {
  const FragmentResult fr = find_fragments(L.p, L.b, L.boundary, L.initial);
  return sample_stages(L.p, L.b, L.cracks, fr, L.initial, L.boundary, PickPoint{tip_x, -kH}, 1e-3,
                       zone);
}

StageSample sample(const Block& L) {
  std::vector<uint8_t> zone;
  return sample(L, zone);
}

// The main crack: from below the tip, through the crushed rock, up to (6 mm, top_y).
void main_crack(Block& L, double top_y) { cut_along(L, -1e-3, -kH - 0.9e-3, 6e-3, top_y); }

// The outlined fragments, sealed at half the analysis' link distance (0.75 D).
FragmentResult outlined(const Block& L) {
  return outlined_fragments(L.p, L.b, L.cracks, L.boundary, L.initial, 0.75 * 2 * kR, 1.0);
}

// The cracks cut a piece off, but it is not the chip.
void expect_piece_but_no_chip(const Block& L) {
  ASSERT_FALSE(outlined(L).fragments.empty());  // the piece is cut off
  const StageSample s = sample(L);
  EXPECT_GT(s.zone_discs, 0);
  EXPECT_EQ(s.chip_length, 0.0);
}

}  // namespace

TEST(CutStages, MainCrackFromTheZoneToTheSurfaceOutlinesTheChip) {
  Block L = block(24, 14);
  crush(L, 1.5e-3);
  main_crack(L, 0.5e-3);  // ends above the top
  const StageSample s = sample(L);
  EXPECT_GT(s.zone_discs, 0);
  // The chip: the wedge between the left face, the top and the crack, above the zone.
  EXPECT_GT(s.chip_length, 4e-3);
  EXPECT_LT(s.chip_length, 8e-3);
  EXPECT_GT(s.chip_area, 4e-6);
}

TEST(CutStages, ChipLiftedOffTheZoneIsStillTheChip) {
  // Once the main crack opens, the chip rides up the rake face, clear of the zone; its
  // bonds to the zone, broken, still say where it came from.
  Block L = block(24, 14);
  crush(L, 1.5e-3);
  main_crack(L, 0.5e-3);
  const StageSample before = sample(L);
  ASSERT_GT(before.chip_length, 0.0);
  const FragmentResult o = outlined(L);
  for (size_t i = 0; i < L.p.size(); ++i)
    if (o.id[i] == 1) L.p.y[i] += 3e-3;  // well clear: its damaged discs leave the zone too
  const StageSample after = sample(L);
  EXPECT_NEAR(after.chip_length, before.chip_length, 1e-12);
}

TEST(CutStages, TheZoneIsRememberedWhenTheTipMovesOn) {
  // Seen from a tip 15 mm further on, no damaged disc is near it: the zone is the one
  // gathered at the earlier check, and the chip is still tied to it.
  Block L = block(24, 14);
  crush(L, 1.5e-3);
  main_crack(L, 0.5e-3);
  std::vector<uint8_t> zone;
  const StageSample first = sample(L, zone);
  ASSERT_GT(first.chip_length, 0.0);
  const StageSample later = sample(L, zone, 15e-3);
  EXPECT_EQ(later.zone_discs, 0);
  EXPECT_NEAR(later.chip_length, first.chip_length, 1e-12);
  std::vector<uint8_t> fresh;
  EXPECT_EQ(sample(L, fresh, 15e-3).chip_length, 0.0);
}

TEST(CutStages, ChipTiedToTheZoneThroughBrokenRockNotThroughTheBody) {
  // Six discs in a row, bonded 0-1-2-3-4-5 (bonds 1-2 and 3-4 broken): 0 and 5 body,
  // 1 a crushed zone disc, 2 a broken piece (fragment 2), 3 the chip (fragment 1), and
  // fragment 3 (disc 4) beyond the chip. The chip and fragment 3 reach the zone through
  // the piece; a fragment whose only way to the zone is through the body does not.
  FragmentResult o;
  o.id = {kRockBody, kCrushed, 2, 1, 3, kRockBody};
  o.fragments.resize(3);
  BondState b;
  b.i = {0, 1, 2, 3, 4};
  b.j = {1, 2, 3, 4, 5};
  b.intact = {1, 0, 1, 0, 1};
  const std::vector<uint8_t> zone = {0, 1, 0, 0, 0, 0};
  const std::vector<char> tied = fragments_tied_to_zone(b, o, zone);
  EXPECT_TRUE(tied[1] && tied[2] && tied[3]);
  // Cut the piece out of the chain: fragment 1 now meets the zone only through the body.
  o.id = {kRockBody, kCrushed, kRockBody, 1, 2, kRockBody};
  o.fragments.resize(2);
  const std::vector<char> through_body = fragments_tied_to_zone(b, o, zone);
  EXPECT_FALSE(through_body[1] || through_body[2]);
  EXPECT_THROW(fragments_tied_to_zone(b, o, std::vector<uint8_t>(3, 0)), std::runtime_error);
}

TEST(CutStages, CrackShortOfTheSurfaceOutlinesNoChip) {
  Block L = block(24, 14);
  crush(L, 1.5e-3);
  main_crack(L, -2.2e-3);  // stops some 2 mm below the top: the bridge holds
  const StageSample s = sample(L);
  EXPECT_GT(s.zone_discs, 0);
  EXPECT_EQ(s.chip_length, 0.0);
}

TEST(CutStages, PieceCutOffAwayFromTheZoneIsNotTheChip) {
  // A crack from the left face 2 mm deep to the top cuts off a corner that does not reach
  // the crushing zone round the tip, 5 mm deep: that piece is not the chip.
  Block L = block(24, 14);
  crush(L, 1.5e-3);
  cut_along(L, -1e-3, -2.5e-3, 10e-3, 0.5e-3);
  expect_piece_but_no_chip(L);
}

TEST(CutStages, PieceAtTheZoneBelowTheSurfaceIsNotTheChip) {
  // Cracks that cut off a block beside the crushing zone, 2.5 mm below the top at its
  // highest: it touches the zone but the main crack has not reached the free surface.
  Block L = block(24, 14);
  crush(L, 1.5e-3);
  cut_along(L, 0.5e-3, -4.2e-3, 5e-3, -2.5e-3);
  cut_along(L, 5e-3, -2.5e-3, 5e-3, -7e-3);
  cut_along(L, 5e-3, -7e-3, 0.5e-3, -5.8e-3);
  expect_piece_but_no_chip(L);
}

namespace {

// Samples every 0.05 mm to 2 mm: a zone from 0.3 mm, a radial crack from 0.5, the chip
// from chip_at (none if < 0).
std::vector<std::vector<double>> rows(double chip_at) {
  std::vector<std::vector<double>> out;
  for (int k = 1; k <= 40; ++k) {
    const double q = 0.05 * k;
    const bool zone = q >= 0.3 - 1e-9, radial = q >= 0.5 - 1e-9;
    const bool chip = chip_at >= 0 && q >= chip_at - 1e-9;
    out.push_back({q, zone ? 5.0 : 0.0, zone ? 3.0 : 0.0, radial ? 1.0 : 0.0, chip ? 20.0 : 0.0,
                   chip ? 90.0 : 0.0});
  }
  return out;
}

// F_c rises to a peak just before peak_at [mm], then falls to a tenth.
ForceHistory force(double peak_at) {
  ForceHistory f;
  for (int k = 0; k <= 200; ++k) {
    const double q = 0.01 * k;
    f.penetration.push_back(q * 1e-3);
    f.fc.push_back(q < peak_at ? 1e5 * q : 1e4);
  }
  return f;
}

// n cracks at penetrations 0.1, 0.11, ... mm, at dx_mm in front of the tip point at
// their time (the tip ends at x = 10 mm after 2 mm of penetration) and 1 mm above it.
std::vector<CrackEvent> first_cracks(int n, double dx_mm) {
  std::vector<CrackEvent> out;
  for (int k = 0; k < n; ++k) {
    CrackEvent c{};
    c.penetration = (0.1 + 0.01 * k) * 1e-3;
    c.x = 10e-3 - (2e-3 - c.penetration) + dx_mm * 1e-3;
    c.y = -kH + 1e-3;
    out.push_back(c);
  }
  return out;
}

}  // namespace

TEST(CutStages, SummaryTimesEachStageAndTheForceDrop) {
  const auto j =
      stages_summary(rows(1.2), first_cracks(12, 1.0), force(1.2), PickPoint{10e-3, -kH}, 2e-3);
  EXPECT_TRUE(j["stage1_first_cracks_at_tip"].get<bool>());
  EXPECT_EQ(j["first_cracks_looked_at"].get<int>(), 10);
  EXPECT_EQ(j["first_cracks_ahead_of_tip"].get<int>(), 10);
  EXPECT_NEAR(j["first_crack_mm"].get<double>(), 0.1, 1e-9);
  EXPECT_NEAR(j["zone_with_radial_crack_mm"].get<double>(), 0.5, 1e-9);
  EXPECT_NEAR(j["main_crack_to_surface_mm"].get<double>(), 1.2, 1e-9);
  EXPECT_TRUE(j["force_drops_at_chip"].get<bool>());
  EXPECT_GT(j["force_before_chip_N"].get<double>(), j["force_after_chip_N"].get<double>());
  EXPECT_TRUE(j["all_stages"].get<bool>());
  EXPECT_EQ(j["surface_chip_length_mm_at_end"].get<double>(), 20.0);
  const std::string line = stages_line(j, 2e-3);
  EXPECT_NE(line.find("crushing zone with a radial crack: at 0.50 mm"), std::string::npos) << line;
  EXPECT_NE(line.find("free surface: at 1.20 mm (chip 20.0 mm long at the end); F_c falls"),
            std::string::npos)
      << line;
}

TEST(CutStages, SummarySaysWhichStageFails) {
  const PickPoint tip{10e-3, -kH};
  // Cracks behind the tip (they would be in front of where it ends: the tip's motion counts).
  const auto behind = stages_summary(rows(1.2), first_cracks(10, -0.5), force(1.2), tip, 2e-3);
  EXPECT_FALSE(behind["stage1_first_cracks_at_tip"].get<bool>());
  EXPECT_FALSE(behind["all_stages"].get<bool>());
  // Cracks far ahead, beyond half the cut depth.
  const auto far = stages_summary(rows(1.2), first_cracks(10, 3.0), force(1.2), tip, 2e-3);
  EXPECT_FALSE(far["stage1_first_cracks_at_tip"].get<bool>());
  // No chip: stage 3 fails, no force verdict.
  const auto nochip = stages_summary(rows(-1), first_cracks(10, 1.0), force(1.2), tip, 2e-3);
  EXPECT_FALSE(nochip["stage3_main_crack_to_surface"].get<bool>());
  EXPECT_TRUE(nochip["main_crack_to_surface_mm"].is_null());
  EXPECT_FALSE(nochip["force_drops_at_chip"].get<bool>());
  EXPECT_NE(stages_line(nochip, 2e-3).find("free surface: not by 2.00 mm"), std::string::npos);
  // The force peaks later than the chip: it does not drop when the chip forms.
  const auto late = stages_summary(rows(1.2), first_cracks(10, 1.0), force(1.8), tip, 2e-3);
  EXPECT_TRUE(late["stage3_main_crack_to_surface"].get<bool>());
  EXPECT_FALSE(late["force_drops_at_chip"].get<bool>());
  EXPECT_FALSE(late["all_stages"].get<bool>());
  // No cracks at all.
  const auto none = stages_summary(rows(-1), {}, force(1.2), tip, 2e-3);
  EXPECT_TRUE(none["first_crack_mm"].is_null());
  EXPECT_FALSE(none["stage1_first_cracks_at_tip"].get<bool>());
}
