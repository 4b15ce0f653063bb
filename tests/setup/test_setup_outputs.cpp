// rockcut: setup's files go through io/atomic_file: a failed write of a material file or
// a specimen cache (a full disk) throws naming the file, and the complete file that was
// there stays (parallel sweep rows read a shared specimen cache while one writes it).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "io/atomic_file.hpp"
#include "setup/material_io.hpp"
#include "setup/specimen.hpp"

using namespace rockcut;

namespace {

std::string slurp(const std::string& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Runs write(path) with ROCKCUT_FAIL_WRITE naming the file; expects an OutputError that
// names it, the earlier content kept and no temp left.
template <class Write>
void expect_failed_write_keeps_old(const std::string& path, Write write) {
  write(path);
  const std::string before = slurp(path);
  ASSERT_FALSE(before.empty());
  const std::string name = path.substr(path.rfind('/') + 1);
  setenv("ROCKCUT_FAIL_WRITE", name.c_str(), 1);
  try {
    write(path);
    ADD_FAILURE() << "the write of " << path << " passed";
  } catch (const OutputError& e) {
    EXPECT_NE(std::string(e.what()).find("'" + path + "'"), std::string::npos) << e.what();
  }
  unsetenv("ROCKCUT_FAIL_WRITE");
  EXPECT_EQ(slurp(path), before);
  EXPECT_FALSE(std::ifstream(path + ".tmp." + std::to_string(getpid())).good());
}

}  // namespace

TEST(SetupOutputs, FailedMaterialWriteKeepsTheOldFile) {
  Material m;
  m.name = "rockW";
  m.kn = 1e11, m.ks = 5e10, m.tn_mean = 1e5, m.ts_mean = 2e5;
  SpecimenSpec sp;
  expect_failed_write_keeps_old(
      ::testing::TempDir() + "/rockcut_outputs_" + std::to_string(getpid()) + ".toml",
      [&](const std::string& p) { save_material(p, m, sp, nullptr); });
}

TEST(SetupOutputs, FailedSpecimenWriteKeepsTheOldCache) {
  Specimen s;
  s.x = {0.0, 0.002}, s.y = {0.0, 0.0}, s.r = {0.001, 0.001};
  expect_failed_write_keeps_old(
      ::testing::TempDir() + "/rockcut_outputs_" + std::to_string(getpid()) + ".specimen",
      [&](const std::string& p) { save_specimen(s, p); });
}
