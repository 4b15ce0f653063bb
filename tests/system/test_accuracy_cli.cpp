// rockcut accuracy --seeds as a user runs it: one quick group, two seeds a setting, two runs
// at once, each seed in its own folder on its own specimen, the report's intervals, and a
// second run that reuses the finished ones (a killed study resumes).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

const std::string kBin = ROCKCUT_BINARY;
const std::string kRoot = std::string(ROCKCUT_SOURCE_DIR);

std::string slurp(const std::string& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> fields(const std::string& row) {
  std::vector<std::string> f;
  std::istringstream in(row);
  for (std::string x; std::getline(in, x, ',');) f.push_back(x);
  if (!row.empty() && row.back() == ',') f.emplace_back();
  return f;
}

// The rows of a CSV (header left out) that hold the quantity.
std::vector<std::vector<std::string>> rows_of(const std::string& csv, const std::string& quantity) {
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);
  std::vector<std::vector<std::string>> out;
  while (std::getline(in, line))
    if (line.find("," + quantity + ",") != std::string::npos) out.push_back(fields(line));
  return out;
}

int count(const std::string& text, const std::string& what) {
  int n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

}  // namespace

TEST(AccuracyCli, TwoSeedsASettingGiveIntervals) {
  const std::string out =
      (fs::temp_directory_path() / ("rockcut_accuracy_seeds_" + std::to_string(getpid()))).string();
  fs::remove_all(out);
  const std::string cmd = kBin + " accuracy --quick --seeds 2 --jobs 2 --group 'cut dt' --out '" +
                          out + "' --scenes '" + kRoot + "/scenes' --material '" + kRoot +
                          "/materials/rock5.toml' > '" + out + ".log' 2>&1";
  const int rc = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(rc) && WEXITSTATUS(rc) == 0) << slurp(out + ".log");
  // Three settings of the quick cut-dt group, two seeds each, a cached specimen a seed.
  for (const char* d : {"case0", "case0-s2", "case1", "case1-s2", "case2", "case2-s2"})
    EXPECT_TRUE(fs::exists(out + "/" + d + "/summary.json")) << d;
  EXPECT_FALSE(fs::exists(out + "/case3"));
  EXPECT_TRUE(fs::exists(out + "/cut_specimen.txt"));
  EXPECT_TRUE(fs::exists(out + "/cut_specimen-s2.txt"));
  // accuracy_seeds.csv: group,knob,value,reference,seed,wall_s,quantity,measured.
  const auto seeds = rows_of(slurp(out + "/accuracy_seeds.csv"), "peak_cutting_force_N");
  ASSERT_EQ(seeds.size(), 6u);
  for (size_t k = 0; k < seeds.size(); ++k) EXPECT_EQ(seeds[k].at(4), k % 2 ? "2" : "1");
  EXPECT_NE(seeds[0].at(7), seeds[1].at(7)) << "two seeds, two specimens, two cuts";
  // Every setting's quantities: a mean with a 95 % interval; the others a difference too.
  const std::string md = slurp(out + "/accuracy.md");
  EXPECT_EQ(count(md, "| cut dt | sim.dt_safety |"), 3) << md;
  // The seeds column of each row; a wall time of 2 s reads " | 2 | " too.
  std::istringstream table(md);
  int rows_with_two_seeds = 0;
  for (std::string line; std::getline(table, line);) {
    if (line.rfind("| cut dt |", 0) != 0) continue;
    std::vector<std::string> cells;
    std::istringstream cs(line);
    for (std::string c; std::getline(cs, c, '|');) cells.push_back(c);
    ASSERT_GT(cells.size(), 4u) << line;
    rows_with_two_seeds += cells[4] == " 2 ";
  }
  EXPECT_EQ(rows_with_two_seeds, 3) << md;
  EXPECT_EQ(count(md, "peak_cutting_force_N "), 3) << md;
  EXPECT_EQ(count(md, "mean_cutting_force_N "), 3) << md;
  EXPECT_EQ(count(md, "outlined_chip_length_mm "), 3) << md;
  EXPECT_GE(count(md, "] ("), 2) << md;  // an interval, then the error and its change
  // accuracy.csv: ...,rel_error,seeds,mean_ci95_lo,mean_ci95_hi,diff,diff_ci95_lo,...
  const std::string csv = slurp(out + "/accuracy.csv");
  ASSERT_EQ(fields(csv.substr(0, csv.find('\n'))).at(10), "mean_ci95_lo");
  const auto rows = rows_of(csv, "peak_cutting_force_N");
  ASSERT_EQ(rows.size(), 3u);
  for (const auto& r : rows) {
    EXPECT_EQ(r.at(9), "2");
    EXPECT_LE(std::stod(r.at(10)), std::stod(r.at(7)));  // lo <= mean <= hi
    EXPECT_GE(std::stod(r.at(11)), std::stod(r.at(7)));
    EXPECT_EQ(r.at(12).empty(), r.at(3) == "1");  // a difference for all but the reference
  }
  // Again into the same folder: every run is read back, none is run, the tables agree.
  const std::string seeds_csv = slurp(out + "/accuracy_seeds.csv");
  fs::remove(out + "/accuracy_seeds.csv");
  const int again = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(again) && WEXITSTATUS(again) == 0) << slurp(out + ".log");
  EXPECT_EQ(count(slurp(out + ".log"), "(done before, reused)"), 6) << slurp(out + ".log");
  EXPECT_EQ(slurp(out + "/accuracy_seeds.csv"), seeds_csv);
  // A marker that is no record stops the study and names it.
  std::ofstream(out + "/case1-s2/accuracy_run.json") << "{\"args\": 3}";
  const int crafted = std::system(cmd.c_str());
  EXPECT_TRUE(WIFEXITED(crafted) && WEXITSTATUS(crafted) != 0);
  EXPECT_NE(slurp(out + ".log").find("case1-s2/accuracy_run.json"), std::string::npos)
      << slurp(out + ".log");
  fs::remove_all(out);
  fs::remove(out + ".log");
}
