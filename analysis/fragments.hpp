// rockcut: fragments (chips) of a cut: clusters of discs still joined by intact bonds.
// Pure functions over the state arrays; the caller says which discs touch the
// fixed boundary and how many bonds each disc had at the start.
#pragma once
#include <cstdint>
#include <vector>

#include "engine/state.hpp"
#include "engine/walls.hpp"

namespace rockcut {

// Per-disc fragment labels.
constexpr int kRockBody = 0;   // a bonded cluster that holds a boundary disc
constexpr int kCrushed = -1;   // lost every bond it had (or sits in a cluster below min_discs)
constexpr int kUnbonded = -2;  // never had a bond and touches no boundary

struct FragmentParams {
  int min_discs = 2;  // smallest cluster counted as a fragment (chip)
};

struct Fragment {
  int discs = 0;
  double area = 0;          // sum of pi r^2 [m^2] (per unit thickness)
  double feret = 0;         // largest distance between two points of the chip [m]
  double cx = 0, cy = 0;    // area-weighted centroid [m]
  uint32_t first_disc = 0;  // smallest disc index in the chip (tie-break key)
};

struct FragmentResult {
  // id[i]: kRockBody, kCrushed, kUnbonded, or k >= 1 for fragment k, numbered
  // by disc count descending, then area descending, then smallest disc index.
  std::vector<int> id;
  std::vector<Fragment> fragments;  // fragments[k - 1] describes id k
  int body_discs = 0;
  int crushed_discs = 0;
  double crushed_area = 0;  // [m^2]
};

// Labels every disc. boundary[i] != 0 marks a disc touching the fixed
// boundary; initial_bonds[i] is its bond count when the specimen was bonded.
// Deterministic: the result depends on the arrays only, not on bond order.
// Throws std::runtime_error when array sizes disagree or a bond index is out of range.
FragmentResult find_fragments(const ParticleState& p, const BondState& bonds,
                              const std::vector<uint8_t>& boundary,
                              const std::vector<uint32_t>& initial_bonds,
                              const FragmentParams& fp = {});

// Bonds per disc; with intact_only, only the intact ones. Call it right after
// bonding to get initial_bonds.
std::vector<uint32_t> bonds_per_disc(const BondState& bonds, size_t n_discs, bool intact_only);

// Flags discs whose surface is within tol [m] of any wall of the given groups
// (e.g. the fixed bottom and far-side walls).
std::vector<uint8_t> discs_touching_walls(const ParticleState& p, const WallSet& walls,
                                          const std::vector<int>& groups, double tol);

// Exact Feret diameter of a union of discs: max over pairs of |ci - cj| + ri + rj
// (i = j included). Only discs that can be extreme in some direction are paired:
// the convex hull vertices of the centres and the discs whose radius exceeds
// their centre's depth inside that hull by at least the smallest radius.
double feret_diameter(const std::vector<double>& x, const std::vector<double>& y,
                      const std::vector<double>& r);

// Convex hull of points (Andrew's monotone chain), counter-clockwise, collinear
// points dropped; returns indices into x, y.
std::vector<uint32_t> convex_hull(const std::vector<double>& x, const std::vector<double>& y);

// Area [m^2] and perimeter [m] of a closed polygon given by indices.
double polygon_area(const std::vector<double>& x, const std::vector<double>& y,
                    const std::vector<uint32_t>& idx);
double polygon_perimeter(const std::vector<double>& x, const std::vector<double>& y,
                         const std::vector<uint32_t>& idx);

}  // namespace rockcut
