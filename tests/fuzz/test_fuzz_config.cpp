// rockcut: a bounded libFuzzer run of the scene parser (tests/fuzz/run.sh, ~30 s plus the
// clang build); skipped without clang++-14. Filter it out with ctest -E Fuzz.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <string>

TEST(FuzzSceneParser, ThirtySecondsWithoutAFinding) {
  const std::string bin = ROCKCUT_BINARY;
  const std::string build = bin.substr(0, bin.rfind('/')) + "/fuzz";
  const std::string root = std::string(ROCKCUT_TEST_DATA) + "/../..";
  const char* secs = std::getenv("ROCKCUT_FUZZ_SECONDS");
  const std::string cmd = "BUILD_DIR='" + build + "' '" + root + "/tests/fuzz/run.sh' " +
                          (secs ? secs : "30") + " > '" + build + ".log' 2>&1";
  const int st = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(st));
  if (WEXITSTATUS(st) == 77) GTEST_SKIP() << "clang++-14 not available";
  EXPECT_EQ(WEXITSTATUS(st), 0) << "libFuzzer found an input that breaks the scene parser; see "
                                << build << ".log and " << build << "/crash-*";
}
