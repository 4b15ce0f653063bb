// `rockcut reproduce --quick` end to end: the report exists, names every part the
// issue lists, embeds its images and marks the paper's trends.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace fs = std::filesystem;

TEST(Reproduce, QuickReportHasEveryPart) {
  // The pid in the name: test runs of other checkouts on the same machine must not share
  // the folder (the second would stop at its lock).
  const fs::path out =
      fs::temp_directory_path() / ("rockcut_reproduce_quick_" + std::to_string(getpid()));
  fs::remove_all(out);
  const std::string cmd = std::string(ROCKCUT_BINARY) + " reproduce --quick --out " + out.string() +
                          " > " + (out.string() + ".log") + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  std::ifstream in(out / "report.md");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string md = ss.str();
  for (const char* part : {"Table 2", "Fig. 4b", "Fig. 7", "Fig. 9a", "Fig. 10", "Table 3",
                           "Fig. 11", "trends", "Specific energy", "Analytical", "Run time", "git"})
    EXPECT_NE(md.find(part), std::string::npos) << part;
  EXPECT_TRUE(md.find("reproduced") != std::string::npos);
  // The long cut: one seed of a short one, its table beside the analytical forces.
  for (const char* part : {"Linear cut", "QUICK mode: a 10 mm cut", "mean Fc / Evans",
                           "mean Fc / Nishimatsu", "Fewer than 3 seeds", "long cut (1 seeds)"})
    EXPECT_NE(md.find(part), std::string::npos) << part << "\n" << md;
  EXPECT_TRUE(fs::exists(out / "long-cut" / "long_cut.json"));
  EXPECT_TRUE(fs::exists(out / "long-cut" / "runs" / "s1" / "summary.json"));
  std::ifstream hin(out / "report.html");
  std::stringstream hs;
  hs << hin.rdbuf();
  EXPECT_NE(hs.str().find("data:image/png;base64,"), std::string::npos);
  // Every part ran as a child with its output kept beside its results.
  for (const char* part : {"ucs-rock5", "cut-rock5"}) {
    EXPECT_TRUE(fs::exists(out / part / "stdout.log")) << part;
    EXPECT_TRUE(fs::exists(out / part / "stderr.log")) << part;
  }
  if (!HasFailure()) {  // kept to look at otherwise
    fs::remove_all(out);
    fs::remove(out.string() + ".log");
  }
}
