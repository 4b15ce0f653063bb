// rockcut: specimen generation, bonding and the specimen file.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>

#include "setup/bonds.hpp"
#include "setup/specimen.hpp"

using namespace rockcut;

namespace {

SpecimenSpec small_spec() {
  SpecimenSpec s;
  s.width = 0.012;
  s.height = 0.024;
  return s;
}

const Specimen& shared_specimen() {
  static const Specimen s = make_specimen(small_spec(), 42);
  return s;
}

// Contacts of disc k with gap below tol: discs by brute force, and the box walls.
int contacts_of(const Specimen& s, size_t k, double tol) {
  int n = 0;
  for (size_t j = 0; j < s.size(); ++j)
    if (j != k && std::hypot(s.x[j] - s.x[k], s.y[j] - s.y[k]) - s.r[j] - s.r[k] < tol) ++n;
  const SpecimenSpec& p = s.spec;
  n += s.x[k] - s.r[k] - p.x0 < tol;
  n += p.x0 + p.width - s.x[k] - s.r[k] < tol;
  n += s.y[k] - s.r[k] - p.y0 < tol;
  n += p.y0 + p.height - s.y[k] - s.r[k] < tol;
  return n;
}

}  // namespace

TEST(Specimen, PorosityAndRadii) {
  const Specimen& s = shared_specimen();
  ASSERT_GT(s.size(), 200u);
  // The frictionless packing jams near porosity 0.17 for this radius ratio; relaxing
  // the locked-in stress then loosens it slightly (docs/findings/calibration.md).
  EXPECT_NEAR(s.report.porosity, s.spec.porosity, 0.03);
  double solid = 0.0;
  for (double r : s.r) solid += M_PI * r * r;
  EXPECT_NEAR(1.0 - solid / (s.spec.width * s.spec.height), s.report.porosity, 1e-12);
  EXPECT_GE(s.report.rmin, 0.97 * s.spec.rmin);  // the stress relaxation shrinks all radii (~1.5 %)
  EXPECT_LE(s.report.rmax, 1.35 * s.spec.rmax);  // floaters may grow (at most 30 %, then 2 %)
  EXPECT_GT(s.report.coordination, 3.0);
  EXPECT_LT(s.report.residual_stress, 20e6);
}

TEST(Specimen, NoFloaters) {
  const Specimen& s = shared_specimen();
  const double tol = s.spec.gap_tol * s.report.rmean;
  for (size_t k = 0; k < s.size(); ++k) EXPECT_GE(contacts_of(s, k, tol), 3) << "disc " << k;
}

TEST(Specimen, EveryContactBonded) {
  const Specimen& s = shared_specimen();
  Model m;
  Material mat;
  mat.bond = BondModel::kContact;
  mat.tn_mean = 1e4;
  mat.tn_std = 2.5e3;
  mat.ts_mean = 2e4;
  mat.ts_std = 5e3;
  m.params.materials = {mat};
  add_specimen_discs(m, s, 0);
  const double tol = s.spec.gap_tol * s.report.rmean;
  const size_t nb = install_bonds(m, mat, tol, 7);
  size_t expect = 0;
  for (size_t i = 0; i < s.size(); ++i)
    for (size_t j = i + 1; j < s.size(); ++j)
      expect += std::hypot(s.x[j] - s.x[i], s.y[j] - s.y[i]) - s.r[i] - s.r[j] < tol;
  EXPECT_EQ(nb, expect);
  EXPECT_EQ(m.bonds.size(), expect);
  double mean = 0.0;
  for (size_t k = 0; k < nb; ++k) {
    EXPECT_GT(m.bonds.tn[k], 0.0);
    EXPECT_LT(m.bonds.i[k], m.bonds.j[k]);
    mean += m.bonds.tn[k] / double(nb);
  }
  EXPECT_NEAR(mean, 1e4, 0.1e4);  // truncation at 0 is 4 sigma away
  // Same seed, same strengths.
  Model m2;
  m2.params.materials = {mat};
  add_specimen_discs(m2, s, 0);
  install_bonds(m2, mat, tol, 7);
  EXPECT_EQ(m.bonds.tn, m2.bonds.tn);
  EXPECT_EQ(m.bonds.ts, m2.bonds.ts);
}

TEST(Specimen, SameSeedSameBits) {
  const Specimen a = make_specimen(small_spec(), 42);
  const Specimen& b = shared_specimen();
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.y, b.y);
  EXPECT_EQ(a.r, b.r);
  const Specimen c = make_specimen(small_spec(), 43);
  EXPECT_NE(a.x, c.x);
}

TEST(Specimen, CircleInsideItsBox) {
  SpecimenSpec sp;
  sp.shape = SpecimenShape::kCircle;
  sp.diameter = 0.014;
  const Specimen s = make_specimen(sp, 3);
  ASSERT_GT(s.size(), 100u);
  for (size_t k = 0; k < s.size(); ++k)
    EXPECT_LT(std::hypot(s.x[k], s.y[k]) + s.r[k], 0.5 * sp.diameter + 1e-5);
}

TEST(Specimen, FileRoundTripAndErrors) {
  const Specimen& s = shared_specimen();
  const std::string path = ::testing::TempDir() + "/rockcut_specimen.txt";
  save_specimen(s, path);
  const Specimen t = load_specimen(path);
  EXPECT_EQ(t.x, s.x);
  EXPECT_EQ(t.y, s.y);
  EXPECT_EQ(t.r, s.r);
  EXPECT_EQ(t.seed, s.seed);
  EXPECT_EQ(t.spec.width, s.spec.width);
  EXPECT_EQ(t.report.porosity, s.report.porosity);
  {
    std::ofstream f(path);
    f << "rockcut-specimen 1\nshape rectangle\nwidht 0.1\n";
  }
  try {
    load_specimen(path);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("widht"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  {
    std::ofstream f(path);
    f << "rockcut-specimen 1\ndiscs 2\n0 0 0.001\n0 0 -1\n";
  }
  EXPECT_THROW(load_specimen(path), std::runtime_error);
  std::remove(path.c_str());
}

// The report says whether the packing reached its equilibrium target and, if not, why
// (the file used to record a ratio of 1.27 against 0.001 without a word); the record of
// the cycling survives the specimen file.
TEST(Specimen, ReportSaysWhetherEquilibriumWasReached) {
  SpecimenSpec sp;
  sp.width = sp.height = 0.008;
  const Specimen s = make_specimen(sp, 3);
  EXPECT_GE(s.report.ubf_cycled, 0.0);
  EXPECT_TRUE(s.report.cycling_capped == 0 || s.report.cycling_capped == 1);
  const std::string note = specimen_equilibrium_note(s);
  EXPECT_EQ(specimen_in_equilibrium(s), s.report.ubf_ratio < sp.ubf_ratio);
  if (!specimen_in_equilibrium(s)) {
    EXPECT_NE(note.find("not reached"), std::string::npos) << note;
    EXPECT_NE(note.find(s.report.cycling_capped ? "ran out of its cycles" : "floater pass"),
              std::string::npos)
        << note;
  }
  EXPECT_NE(specimen_report(s).find(note), std::string::npos);
  const std::string path = ::testing::TempDir() + "rockcut_specimen_equilibrium.txt";
  save_specimen(s, path);
  const Specimen back = load_specimen(path);
  EXPECT_EQ(back.report.ubf_cycled, s.report.ubf_cycled);
  EXPECT_EQ(back.report.cycling_capped, s.report.cycling_capped);
  EXPECT_EQ(specimen_equilibrium_note(back), note);
}
