// rockcut: the engine's list invariants (engine/validate.hpp) hold after a rebuild and
// are found broken when a list is tampered with.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <utility>

#include "engine/engine.hpp"
#include "engine/validate.hpp"
#include "setup/bonds.hpp"

using namespace rockcut;

namespace {

// Two rows of 12 touching discs, every neighbour pair in a row bonded; the pairs between
// the rows are within the skin but apart (unbonded pairs).
Model bonded_rows() {
  Model m;
  Material mat;
  mat.kn = 1e9;
  mat.ks = 4e8;
  mat.mu = 0.5;
  mat.bond = BondModel::kContact;
  mat.tn_mean = mat.ts_mean = 1e4;
  mat.tn_std = mat.ts_std = 0.0;
  m.params.materials = {mat};
  const double r = 1e-3;
  for (int row = 0; row < 2; ++row)
    for (int k = 0; k < 12; ++k)
      m.p.add(2 * r * k + row * r, row * (std::sqrt(3.0) * r + 0.12e-3), r, mat.density, 1.0, 0);
  // Touching neighbours in a row (gap 0) are bonded; the rows stand 0.12 mm apart.
  install_bonds(m, mat, 1e-6, 1);
  return m;
}

}  // namespace

TEST(EngineValidate, ListsHoldAfterARebuild) {
  Model m = bonded_rows();
  Engine e(m);
  e.run(20);
  m.need_rebuild = true;
  e.run(1);
  EXPECT_NO_THROW(validate_pairs(m, true));
  EXPECT_EQ(m.contacts.bonded, 22u);                // 11 in each row
  EXPECT_GT(m.contacts.size(), m.contacts.bonded);  // unbonded pairs between the rows
}

TEST(EngineValidate, TamperedListsAreFound) {
  Model m = bonded_rows();
  Engine e(m);
  Model swapped = m;  // i, j exchanged: i is no longer the disc of the lower id
  std::swap(swapped.contacts.i[0], swapped.contacts.j[0]);
  EXPECT_THROW(validate_pairs(swapped, false), std::logic_error);
  Model unlisted = m;  // the bond list declared empty: its intact bonds stand outside it
  unlisted.contacts.bonded = 0;
  EXPECT_THROW(validate_pairs(unlisted, false), std::logic_error);
  Model dead = m;  // a bond broken since the rebuild: in the bond list until the next one
  dead.bonds.intact[size_t(dead.contacts.bond[0])] = 0;
  EXPECT_NO_THROW(validate_pairs(dead, false));
  EXPECT_THROW(validate_pairs(dead, true), std::logic_error);
  Model unsorted = m;  // two unbonded pairs out of order
  const size_t a = unsorted.contacts.bonded, b = a + 1;
  ASSERT_LT(b, unsorted.contacts.size());
  std::swap(unsorted.contacts.i[a], unsorted.contacts.i[b]);
  std::swap(unsorted.contacts.j[a], unsorted.contacts.j[b]);
  EXPECT_THROW(validate_pairs(unsorted, false), std::logic_error);
}
