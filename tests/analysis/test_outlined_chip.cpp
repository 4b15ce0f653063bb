// rockcut: the chip outlined by cracks, on a hexagonal lattice with a cut through it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "analysis/outlined_chip.hpp"

using namespace rockcut;

namespace {

constexpr double kR = 0.5e-3;

// nx x ny hexagonal lattice of touching discs, every neighbour pair bonded; the
// bonds between rows `cut` and cut + 1 are broken (with a crack event each) except
// `gap` consecutive ones from the middle of the interface.
struct Lattice {
  ParticleState p;
  BondState b;
  std::vector<CrackEvent> cracks;
  std::vector<uint8_t> boundary;
  std::vector<uint32_t> initial;
};

Lattice lattice(int nx, int ny, int cut, int gap) {
  Lattice L;
  const double dy = std::sqrt(3.0) * kR;
  for (int row = 0; row < ny; ++row)
    for (int col = 0; col < nx; ++col) {
      L.p.x.push_back(kR + 2 * kR * col + (row % 2 ? kR : 0.0));
      L.p.y.push_back(kR + dy * row);
      L.p.r.push_back(kR);
      L.boundary.push_back(row == 0);
    }
  std::vector<uint32_t> across;  // bond indices across the cut, in x order
  for (uint32_t i = 0; i < L.p.x.size(); ++i)
    for (uint32_t j = i + 1; j < L.p.x.size(); ++j) {
      if (std::hypot(L.p.x[j] - L.p.x[i], L.p.y[j] - L.p.y[i]) > 2 * kR * 1.001) continue;
      const int ri = int(i) / nx, rj = int(j) / nx;
      if (ri == cut && rj == cut + 1) across.push_back(uint32_t(L.b.i.size()));
      L.b.i.push_back(i), L.b.j.push_back(j), L.b.intact.push_back(1);
    }
  std::sort(across.begin(), across.end(), [&](uint32_t a, uint32_t c) {
    return L.p.x[L.b.i[a]] + L.p.x[L.b.j[a]] < L.p.x[L.b.i[c]] + L.p.x[L.b.j[c]];
  });
  const int first_gap = int(across.size()) / 2;
  for (int k = 0; k < int(across.size()); ++k) {
    if (k >= first_gap && k < first_gap + gap) continue;
    const uint32_t bi = across[k];
    L.b.intact[bi] = 0;
    CrackEvent c{};
    c.i = L.b.i[bi], c.j = L.b.j[bi];
    c.x = 0.5 * (L.p.x[c.i] + L.p.x[c.j]), c.y = 0.5 * (L.p.y[c.i] + L.p.y[c.j]);
    L.cracks.push_back(c);
  }
  L.initial = bonds_per_disc(L.b, L.p.x.size(), false);
  return L;
}

// Half the link distance of the cut analysis: 0.75 mean diameters.
constexpr double kSeal = 0.75 * 2 * kR;

}  // namespace

TEST(OutlinedChip, ClosedCutDetachesByEitherDefinition) {
  const Lattice L = lattice(12, 8, 3, 0);
  const FragmentResult plain = find_fragments(L.p, L.b, L.boundary, L.initial);
  ASSERT_EQ(plain.fragments.size(), 1u);
  EXPECT_EQ(plain.fragments[0].discs, 12 * 4);
  const FragmentResult o =
      outlined_fragments(L.p, L.b, L.cracks, L.boundary, L.initial, kSeal, 1.0);
  ASSERT_GE(o.fragments.size(), 1u);
  // The discs along the cut lose their bonds near the crack points; the rest of the
  // upper block is the chip.
  EXPECT_GT(o.fragments[0].discs, 12 * 2);
}

TEST(OutlinedChip, OneBondBridgeIsClosedThreeAreNot) {
  // Contact points along the interface are R apart: a single intact bond lies R from
  // the cracks on both sides (< 0.75 D, closed); the middle of three lies 2R = D from
  // the nearest crack (> 0.75 D), so that bridge holds, as a crack chain with a gap
  // wider than the link distance is two chains.
  const Lattice one = lattice(12, 8, 3, 1);
  EXPECT_TRUE(find_fragments(one.p, one.b, one.boundary, one.initial).fragments.empty());
  const FragmentResult o1 =
      outlined_fragments(one.p, one.b, one.cracks, one.boundary, one.initial, kSeal, 1.0);
  ASSERT_GE(o1.fragments.size(), 1u);
  EXPECT_GT(o1.fragments[0].discs, 12 * 2);

  const Lattice three = lattice(12, 8, 3, 3);
  const FragmentResult o3 =
      outlined_fragments(three.p, three.b, three.cracks, three.boundary, three.initial, kSeal, 1.0);
  for (const Fragment& f : o3.fragments) EXPECT_LT(f.discs, 12);  // no big chip
}

TEST(OutlinedChip, CracksAfterTheStopAndZeroRadiusSealNothing) {
  Lattice L = lattice(12, 8, 3, 1);
  for (CrackEvent& c : L.cracks) c.penetration = 2.0;
  const BondState s = sealed_bonds(L.p, L.b, L.cracks, kSeal, 1.0);
  EXPECT_EQ(s.intact, L.b.intact);
  const BondState z = sealed_bonds(L.p, L.b, L.cracks, 0.0, 10.0);
  EXPECT_EQ(z.intact, L.b.intact);
}
