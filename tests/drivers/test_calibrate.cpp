// rockcut: material files and the calibration driver.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>

#include "drivers/calibrate.hpp"
#include "setup/material_io.hpp"

using namespace rockcut;

namespace {

std::string tmp(const std::string& name) { return ::testing::TempDir() + "/" + name; }

void write(const std::string& path, const std::string& text) {
  std::ofstream f(path);
  f << text;
}

// The error message of loading text as a material file.
std::string load_error(const std::string& text) {
  const std::string path = tmp("rockcut_bad.toml");
  write(path, text);
  try {
    load_material(path);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

const char* kGood =
    "name = \"r\"\nkn_N_per_m = 1.0e10\nkn_over_ks = 2.0\nbond = \"contact\"\n"
    "tn_mean_N = 1.0e4\nts_mean_N = 2.0e4\n";

}  // namespace

TEST(MaterialIO, RoundTrip) {
  Material m;
  m.name = "rockX";
  m.density = 2650.0;
  m.kn = 1.2345678901e11;
  m.ks = m.kn / 1.75;
  m.mu = 0.45;
  m.bond = BondModel::kContact;
  m.tn_mean = 1.5e5, m.tn_std = 3.75e4, m.ts_mean = 3e5, m.ts_std = 7.5e4;
  SpecimenSpec sp;
  sp.rmin = 0.35e-3, sp.rmax = 0.55e-3, sp.porosity = 0.15, sp.width = 0.03, sp.height = 0.06;
  sp.diameter = 0.04;
  CalibrationRecord rec;
  rec.present = true;
  rec.ucs_MPa = 100.5, rec.tensile_MPa = 12.25, rec.E_GPa = 40, rec.poisson = 0.21;
  rec.seeds = 3, rec.iterations = 4, rec.seconds = 55.5;
  const std::string path = tmp("rockcut_mat.toml");
  save_material(path, m, sp, &rec);
  SpecimenSpec sp2;
  CalibrationRecord rec2;
  const Material m2 = load_material(path, &sp2, &rec2);
  EXPECT_EQ(m2.name, m.name);
  EXPECT_DOUBLE_EQ(m2.density, m.density);
  EXPECT_NEAR(m2.kn / m.kn, 1.0, 1e-9);
  EXPECT_NEAR(m2.ks / m.ks, 1.0, 1e-9);
  EXPECT_DOUBLE_EQ(m2.mu, m.mu);
  EXPECT_EQ(m2.bond, BondModel::kContact);
  EXPECT_DOUBLE_EQ(m2.tn_mean, m.tn_mean);
  EXPECT_DOUBLE_EQ(m2.ts_std, m.ts_std);
  EXPECT_NEAR(sp2.rmin, sp.rmin, 1e-15);
  EXPECT_NEAR(sp2.rmax, sp.rmax, 1e-15);
  EXPECT_DOUBLE_EQ(sp2.porosity, sp.porosity);
  EXPECT_NEAR(sp2.diameter, sp.diameter, 1e-15);
  EXPECT_TRUE(rec2.present);
  EXPECT_DOUBLE_EQ(rec2.ucs_MPa, 100.5);
  EXPECT_EQ(rec2.seeds, 3);
  std::remove(path.c_str());
}

TEST(MaterialIO, ErrorsNameFileKeyAndValue) {
  const std::string path = tmp("rockcut_bad.toml");
  std::string e = load_error(std::string(kGood) + "frction = 0.5\n");
  EXPECT_NE(e.find(path), std::string::npos) << e;
  EXPECT_NE(e.find("frction"), std::string::npos) << e;
  EXPECT_NE(e.find("0.5"), std::string::npos) << e;
  e = load_error(std::string(kGood) + "friction = \"high\"\n");
  EXPECT_NE(e.find("friction"), std::string::npos) << e;
  EXPECT_NE(e.find("high"), std::string::npos) << e;
  e = load_error(std::string(kGood) + "density_kg_m3 = -5.0\n");
  EXPECT_NE(e.find("density_kg_m3"), std::string::npos) << e;
  EXPECT_NE(e.find("-5"), std::string::npos) << e;
  e = load_error(std::string(kGood) + "[specimen]\nporosity = 0.9\n");
  EXPECT_NE(e.find("specimen.porosity"), std::string::npos) << e;
  e = load_error(std::string(kGood) + "[specimen]\nrmin_m = 0.4\n");
  EXPECT_NE(e.find("specimen.rmin_m"), std::string::npos) << e;
  e = load_error("name = \"r\"\nbond = \"glue\"\nkn_N_per_m = 1e9\n");
  EXPECT_NE(e.find("glue"), std::string::npos) << e;
  e = load_error("name = \"r\"\n");
  EXPECT_NE(e.find("kn_N_per_m"), std::string::npos) << e;
  e = load_error("name = = 3\n");
  EXPECT_NE(e.find(path), std::string::npos) << e;
  EXPECT_EQ(load_error(kGood), "");
}

TEST(MaterialIO, FindMaterialUsesEnvironment) {
  const std::string dir = ::testing::TempDir();
  write(dir + "/rockcut_envmat.toml", kGood);
  setenv("ROCKCUT_MATERIALS", dir.c_str(), 1);
  EXPECT_EQ(find_material("rockcut_envmat"), dir + "/rockcut_envmat.toml");
  EXPECT_THROW(find_material("no_such_rock_anywhere"), std::runtime_error);
  unsetenv("ROCKCUT_MATERIALS");
}

// Every shipped material loads, carries its calibration record and the bond model its
// name says (rockN-pb, rock5-pb-fine: parallel bonds; rockN, rockN-fine: contact bonds).
TEST(MaterialIO, ShippedMaterialsLoad) {
  for (const char* suffix : {"", "-fine", "-pb", "-pb-fine"}) {
    for (int k = 1; k <= 5; ++k) {
      if (std::string(suffix) == "-pb-fine" && k < 5) continue;  // only rock 5 has one
      const std::string name = "rock" + std::to_string(k) + suffix;
      std::string path;
      ASSERT_NO_THROW(path = find_material(name)) << name;
      SpecimenSpec sp;
      CalibrationRecord rec;
      const Material m = load_material(path, &sp, &rec);
      const BondModel want =
          std::string(suffix).rfind("-pb", 0) == 0 ? BondModel::kParallel : BondModel::kContact;
      EXPECT_EQ(m.bond, want) << path;
      EXPECT_TRUE(rec.present) << path;
      EXPECT_GT(want == BondModel::kParallel ? m.pb_tn_mean : m.tn_mean, 0.0) << path;
    }
  }
}

// A one-seed, one-iteration calibration on tiny specimens: the elastic stage must
// land E close to the target (E is linear in kn at fixed kn/ks).
TEST(Calibrate, SmallRunHitsElasticTarget) {
  CalibrationOptions o = calibration_defaults();
  // 16 x 32 mm: on 12 x 24 mm (12 discs across) the lateral strain is too rough for
  // the nu secant to settle in a few runs, and kn/ks ran to its bound.
  o.ucs_spec.width = 0.016;
  o.ucs_spec.height = 0.032;
  o.brazilian_spec.diameter = 0.016;
  o.seeds = {1};
  o.max_strength_iterations = 1;
  o.max_elastic_runs = 4;
  o.verbose = false;
  o.name = "tiny";
  const CalibrationTarget t{100e6, 12e6, 40e9, 0.2};
  const CalibrationResult r = calibrate(t, o);
  EXPECT_NEAR(r.elastic_E / t.E, 1.0, 0.05);
  // One strength iteration with the first-guess tn (UCS far below target here):
  // cracks before the peak soften the tangent E of the full test.
  EXPECT_NEAR(r.E.mean / t.E, 1.0, 0.25);
  EXPECT_GT(r.nu.mean, 0.0);  // the full-test nu of so small a specimen is rough
  EXPECT_LT(r.nu.mean, 0.5);
  EXPECT_GT(r.ucs.mean, 0.0);
  EXPECT_GT(r.tensile.mean, 0.0);
  EXPECT_GE(r.lab_runs, 3);
  const std::string path = tmp("tiny-calibration.md");
  write_calibration_report(r, t, o, path);
  std::ifstream f(path);
  std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("| UCS |"), std::string::npos);
  std::remove(path.c_str());
}

// The seeds' lab runs go side by side on 2 threads; the result must not depend on it.
TEST(Calibrate, SameResultOnOneAndTwoThreads) {
  CalibrationOptions o = calibration_defaults();
  o.ucs_spec.width = 0.012;
  o.ucs_spec.height = 0.024;
  o.brazilian_spec.diameter = 0.012;
  o.seeds = {1, 2};
  o.max_strength_iterations = 2;
  o.max_elastic_runs = 2;
  o.verbose = false;
  const CalibrationTarget t{100e6, 12e6, 40e9, 0.2};
  o.threads = 1;
  const CalibrationResult a = calibrate(t, o);
  o.threads = 2;
  const CalibrationResult b = calibrate(t, o);
  EXPECT_EQ(a.material.kn, b.material.kn);
  EXPECT_EQ(a.material.ks, b.material.ks);
  EXPECT_EQ(a.material.tn_mean, b.material.tn_mean);
  EXPECT_EQ(a.material.ts_mean, b.material.ts_mean);
  EXPECT_EQ(a.ucs.mean, b.ucs.mean);
  EXPECT_EQ(a.tensile.mean, b.tensile.mean);
  EXPECT_EQ(a.E.mean, b.E.mean);
  EXPECT_EQ(a.nu.mean, b.nu.mean);
  ASSERT_EQ(a.log.size(), b.log.size());
  for (size_t k = 0; k < a.log.size(); ++k) {
    // the run times in parentheses differ; everything before them must not
    EXPECT_EQ(a.log[k].substr(0, a.log[k].find(" (")), b.log[k].substr(0, b.log[k].find(" (")));
  }
}
