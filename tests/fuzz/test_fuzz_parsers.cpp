// rockcut: bounded libFuzzer runs of the parsers of every file the program reads back
// (tests/fuzz/run.sh): scene files, checkpoints, specimen caches and material files, in
// one time budget shared by the four (48 s, ROCKCUT_FUZZ_SECONDS to change it) plus the
// clang build of what changed; skipped without clang++-14. Filter it out with ctest -E Fuzz.
// The search is seeded (libFuzzer seed 1, a fixed number of inputs a target from the
// shipped corpus), so that CI runs nearly the inputs that passed here (libFuzzer's corpus
// still drifts a little between runs); open-ended searches for new findings run
// tests/fuzz/run.sh without FUZZ_RNG_SEED (docs/dev/testing.md).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

// Inputs a target: 85-88 % of what the development machine ran in the default 48 s
// (a slower machine stops at the time limit, on fewer inputs of the same search).
constexpr const char* kRuns = "config=90000 checkpoint=45000 specimen=90000 material=36000";

// The log's finding (the sanitizer report, libFuzzer's crash line and run.sh's verdict), so
// that a CI failure shows which target and which input broke without the build folder.
static std::string finding_in(const std::string& log) {
  std::ifstream in(log);
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  size_t from = lines.size() > 60 ? lines.size() - 60 : 0;
  for (size_t i = 0; i < lines.size(); ++i)
    if (lines[i].find("ERROR:") != std::string::npos ||
        lines[i].find("runtime error") != std::string::npos) {
      from = i > 5 ? i - 5 : 0;
      break;
    }
  std::ostringstream out;
  for (size_t i = from; i < lines.size() && i < from + 80; ++i) out << lines[i] << "\n";
  return out.str();
}

TEST(FuzzParsers, SceneCheckpointSpecimenAndMaterialWithoutAFinding) {
  const std::string bin = ROCKCUT_BINARY;
  const std::string build = bin.substr(0, bin.rfind('/')) + "/fuzz";
  const std::string root = std::string(ROCKCUT_TEST_DATA) + "/../..";
  const char* secs = std::getenv("ROCKCUT_FUZZ_SECONDS");
  const std::string cmd = "BUILD_DIR='" + build + "' FUZZ_RNG_SEED=1 FUZZ_TARGET_RUNS='" + kRuns +
                          "' '" + root + "/tests/fuzz/run.sh' " + (secs ? secs : "48") + " > '" +
                          build + ".log' 2>&1";
  const int st = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(st));
  if (WEXITSTATUS(st) == 77) GTEST_SKIP() << "clang++-14 not available";
  EXPECT_EQ(WEXITSTATUS(st), 0) << "libFuzzer found an input that breaks a parser; see " << build
                                << ".log and " << build << "/crash-*\n"
                                << finding_in(build + ".log");
}
