// rockcut: a scene exported for LAMMPS (rockcut export-lammps) runs in Debian's lmp as it
// does in rockcut: the kinetic energies of the unbonded granular box (bench/peers/
// granular_box.toml) agree within 1 % over its first steps, those of the bonded box
// without shear springs (bench/peers/bonded_box.toml) to 1e-6. Skipped without lmp.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "io/csv_table.hpp"
#include "io/lammps_export.hpp"

namespace fs = std::filesystem;

namespace {

const std::string kRoot = std::string(ROCKCUT_TEST_DATA) + "/../..";

struct Compared {
  double translation = 0, rotation = 0, total = 0;  // largest relative differences
};

// Exports the scene, runs it in both codes at the same fixed step, and compares the
// kinetic energies step by step: LAMMPS' half-step energies of step k against rockcut's
// history row k + 1 (its velocities are half a step behind its positions).
Compared run_both(const std::string& scene, const std::string& name, int steps, double dt) {
  const std::string out = (fs::temp_directory_path() / ("rockcut_lammps_" + name)).string();
  fs::remove_all(out);
  const std::string bin = ROCKCUT_BINARY;
  char dts[32];
  std::snprintf(dts, sizeof dts, "%.17g", dt);
  const std::string ex = bin + " export-lammps " + scene + " --out " + out + "/lmp --steps " +
                         std::to_string(steps) + " --dt " + dts + " > /dev/null";
  EXPECT_EQ(std::system(ex.c_str()), 0) << ex;
  const std::string lmp = "cd " + out + "/lmp && OMPI_MCA_btl_vader_single_copy_mechanism=none " +
                          "lmp -in in.lmp -log log.lammps -screen none > lmp.out 2>&1";
  EXPECT_EQ(std::system(lmp.c_str()), 0) << lmp;
  const std::string rc = bin + " run " + scene + " --out " + out +
                         "/rc --quiet --set sim.dt_s=" + dts +
                         " --set run.steps=" + std::to_string(steps);
  EXPECT_EQ(std::system(rc.c_str()), 0) << rc;
  const rockcut::LammpsThermo l = rockcut::read_lammps_thermo(out + "/lmp/log.lammps");
  const rockcut::CsvTable h(out + "/rc/history.csv");
  EXPECT_EQ(l.step.size(), size_t(steps) + 1);
  EXPECT_EQ(h.rows(), size_t(steps) + 1);
  Compared c;
  for (size_t k = 0; k + 1 < h.rows() && k < l.step.size(); ++k) {
    const double kt = h.number(k + 1, "kinetic_translation_J");
    const double kr = h.number(k + 1, "kinetic_rotation_J");
    c.translation = std::max(c.translation, std::fabs(kt / l.ke_half[k] - 1));
    if (l.erot_half[k] > 1e-3 * l.ke_half[k])
      c.rotation = std::max(c.rotation, std::fabs(kr / l.erot_half[k] - 1));
    c.total = std::max(c.total, std::fabs((kt + kr) / (l.ke_half[k] + l.erot_half[k]) - 1));
  }
  return c;
}

bool have_lammps() { return std::system("command -v lmp > /dev/null 2>&1") == 0; }

}  // namespace

// Frictional discs in a walled box: the same to 1e-10 at the first step, within 1 % for
// the first 250 steps; friction then makes the two codes part (LAMMPS takes the tangential
// velocity and the torque at the full radii, rockcut at the contact point), as chaos does.
TEST(LammpsExport, GranularBoxKineticEnergyAgreesOverTheFirstSteps) {
  if (!have_lammps()) GTEST_SKIP() << "lmp not installed (Debian: lammps openmpi-bin)";
  const Compared c = run_both(kRoot + "/bench/peers/granular_box.toml", "granular", 250, 4e-7);
  EXPECT_LT(c.translation, 0.01);
  EXPECT_LT(c.rotation, 0.01);
  EXPECT_LT(c.total, 0.01);
}

// A bonded lattice in which no bond breaks, with negligible shear springs: harmonic bonds
// of the same topology give the same motion.
TEST(LammpsExport, BondedBoxWithoutShearSpringsIsTheSame) {
  if (!have_lammps()) GTEST_SKIP() << "lmp not installed (Debian: lammps openmpi-bin)";
  const Compared c = run_both(kRoot + "/bench/peers/bonded_box.toml", "bonded", 1000, 2e-7);
  EXPECT_LT(c.translation, 1e-6);
  EXPECT_LT(c.total, 1e-6);
}

// What LAMMPS cannot express is refused by name.
TEST(LammpsExport, RefusesWhatLammpsCannotExpress) {
  const std::string bin = ROCKCUT_BINARY;
  const std::string out = (fs::temp_directory_path() / "rockcut_lammps_refused").string();
  const std::string cmd = bin + " export-lammps " + kRoot + "/scenes/incline.toml --out " + out +
                          " > " + out + ".log 2>&1";
  EXPECT_NE(std::system(cmd.c_str()), 0);
  std::ifstream in(out + ".log");
  const std::string msg((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(msg.find("not along x or y"), std::string::npos) << msg;
  const std::string lab =
      bin + " export-lammps " + kRoot + "/scenes/ucs.toml --out " + out + " > " + out + ".log 2>&1";
  EXPECT_NE(std::system(lab.c_str()), 0);
}
