// rockcut: a material's check on held-out seeds: the statistics against closed forms,
// the runs against the lab tests run directly, and the refusals.
#include <gtest/gtest.h>

#include <cmath>

#include "drivers/heldout.hpp"
#include "drivers/labtests.hpp"
#include "setup/material_io.hpp"
#include "setup/specimen.hpp"

using namespace rockcut;

namespace {

const CalibrationTarget kTarget{100e6, 10e6, 50e9, 0.2};

// A small rock5 specimen pair, so that a lab run takes a fraction of a second.
CalibrationOptions small_specs() {
  CalibrationOptions o = calibration_defaults();
  o.ucs_spec.width = 0.008;
  o.ucs_spec.height = 0.016;
  o.brazilian_spec = o.ucs_spec;
  o.brazilian_spec.shape = SpecimenShape::kCircle;
  o.brazilian_spec.diameter = 0.012;
  o.threads = 2;
  return o;
}

}  // namespace

TEST(HeldOut, StatisticsAreTheMeanAndTInterval) {
  // UCS 98, 100, 102, 104 MPa: mean 101, sd sqrt(20/3), t(3) = 3.182.
  const std::vector<std::vector<double>> rows = {{98e6, 10.1e6, 50e9, 0.21},
                                                 {100e6, 10.3e6, 51e9, 0.22},
                                                 {102e6, 10.5e6, 52e9, 0.23},
                                                 {104e6, 10.7e6, 53e9, 0.24}};
  const HeldOutResult r = held_out_stats(rows, kTarget, {11, 12, 13, 14});
  ASSERT_EQ(r.props.size(), 4u);
  const HeldOutProperty& u = r.props[0];
  EXPECT_NEAR(u.mean, 101e6, 1e-3);
  EXPECT_NEAR(u.sd, std::sqrt(20.0 / 3.0) * 1e6, 1e-3);
  const double half = student_t_975(3) * u.sd / 2.0;
  EXPECT_NEAR(student_t_975(3), 3.182, 1e-3);
  EXPECT_NEAR(u.ci.lo, 101e6 - half, 1e-3);
  EXPECT_NEAR(u.ci.hi, 101e6 + half, 1e-3);
  EXPECT_NEAR(u.error, 0.01, 1e-12);
  EXPECT_TRUE(u.met);
  // sigma_t 10.4 MPa: +4 %; E 51.5 GPa: +3 %.
  EXPECT_NEAR(r.props[1].error, 0.04, 1e-12);
  EXPECT_TRUE(r.props[1].met);
  EXPECT_TRUE(r.props[2].met);
  // nu 0.225 against 0.2: an absolute error of 0.025, past 0.02.
  EXPECT_FALSE(r.props[3].relative);
  EXPECT_NEAR(r.props[3].error, 0.025, 1e-12);
  EXPECT_FALSE(r.props[3].met);
  EXPECT_FALSE(r.met);
  const std::string md = held_out_markdown(r, "rockX", {1, 2, 3});
  EXPECT_NE(md.find("11 12 13 14"), std::string::npos) << md;
  EXPECT_NE(md.find("it fitted: 1 2 3"), std::string::npos) << md;
  EXPECT_NE(md.find("**misses**"), std::string::npos) << md;
  EXPECT_NE(md.find("Not every property"), std::string::npos) << md;
}

TEST(HeldOut, MissingOrMalformedValuesAreRefused) {
  EXPECT_THROW(held_out_stats({}, kTarget, {}), std::runtime_error);
  EXPECT_THROW(held_out_stats({{1, 2, 3}}, kTarget, {1}), std::runtime_error);
  EXPECT_THROW(held_out_stats({{1, 2, 3, 4}}, kTarget, {1, 2}), std::runtime_error);
}

TEST(HeldOut, AFittedSeedIsRefusedByNumber) {
  const Material m = load_material(find_material("rock5"));
  try {
    held_out_check(m, kTarget, small_specs(), {7, 2}, {1, 2, 3});
    FAIL() << "a fitted seed was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("seed 2"), std::string::npos) << e.what();
  }
}

// Each seed's values are those of the lab tests run directly on that seed's specimens,
// whatever the threads.
TEST(HeldOut, RunsAreTheLabTestsOfEachSeed) {
  const Material m = load_material(find_material("rock5"));
  CalibrationOptions o = small_specs();
  const HeldOutResult r = held_out_check(m, kTarget, o, {5, 6}, {1, 2, 3});
  ASSERT_EQ(r.props.size(), 4u);
  ASSERT_EQ(r.log.size(), 2u);
  for (int i = 0; i < 2; ++i) {
    const uint64_t seed = 5 + i;
    const UcsResult u = run_ucs(make_specimen(o.ucs_spec, seed), m, o.lab, seed);
    const BrazilianResult b = run_brazilian(make_specimen(o.brazilian_spec, seed), m, o.lab, seed);
    EXPECT_EQ(r.props[0].values[i], u.ucs);
    EXPECT_EQ(r.props[1].values[i], b.sigma_t);
    EXPECT_EQ(r.props[2].values[i], u.E);
    EXPECT_EQ(r.props[3].values[i], u.nu);
  }
  EXPECT_NE(r.props[0].values[0], r.props[0].values[1]) << "two seeds, two specimens";
}
