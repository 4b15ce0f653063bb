// rockcut: bounded libFuzzer runs of the parsers of every file the program reads back
// (tests/fuzz/run.sh): scene files, checkpoints, specimen caches and material files, in
// one time budget shared by the four (48 s, ROCKCUT_FUZZ_SECONDS to change it) plus the
// clang build of what changed; skipped without clang++-14. Filter it out with ctest -E Fuzz.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <string>

TEST(FuzzParsers, SceneCheckpointSpecimenAndMaterialWithoutAFinding) {
  const std::string bin = ROCKCUT_BINARY;
  const std::string build = bin.substr(0, bin.rfind('/')) + "/fuzz";
  const std::string root = std::string(ROCKCUT_TEST_DATA) + "/../..";
  const char* secs = std::getenv("ROCKCUT_FUZZ_SECONDS");
  const std::string cmd = "BUILD_DIR='" + build + "' '" + root + "/tests/fuzz/run.sh' " +
                          (secs ? secs : "48") + " > '" + build + ".log' 2>&1";
  const int st = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(st));
  if (WEXITSTATUS(st) == 77) GTEST_SKIP() << "clang++-14 not available";
  EXPECT_EQ(WEXITSTATUS(st), 0) << "libFuzzer found an input that breaks a parser; see " << build
                                << ".log and " << build << "/crash-*";
}
