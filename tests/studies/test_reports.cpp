// rockcut: the report code of `rockcut accuracy` and `rockcut reproduce`, on hand-made
// inputs: relative errors against each group's reference, the cases, the HTML report.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "studies/accuracy.hpp"
#include "studies/report_study.hpp"
#include "studies/reproduce.hpp"

using namespace rockcut;

namespace {

AccuracyResult result(const std::string& group, bool reference, double q) {
  AccuracyResult r;
  r.c.group = group;
  r.c.scene = "cut";
  r.c.reference = reference;
  r.q["cracks"] = q;
  r.q["steps"] = 1000 * q;  // a count, never compared
  return r;
}

}  // namespace

TEST(Accuracy, ErrorsAreRelativeToTheGroupsReference) {
  std::vector<AccuracyResult> rs = {result("a", true, 200), result("a", false, 150),
                                    result("b", false, 3), result("b", true, 0)};
  AccuracyResult failed = result("a", false, 1);
  failed.failure = "exit code 1";
  rs.push_back(failed);
  compute_accuracy_errors(rs);
  EXPECT_DOUBLE_EQ(rs[0].err.at("cracks"), 0.0);
  EXPECT_DOUBLE_EQ(rs[1].err.at("cracks"), 0.25);
  EXPECT_DOUBLE_EQ(rs[2].err.at("cracks"), 3.0);  // absolute against a reference of 0
  EXPECT_EQ(rs[1].err.count("steps"), 0u);
  EXPECT_TRUE(rs[4].err.empty());  // a failed run has no error
  const std::string md = accuracy_markdown(rs, true);
  EXPECT_NE(md.find("(--quick)"), std::string::npos);
  EXPECT_NE(md.find("cracks 150 (25%)"), std::string::npos) << md;
  EXPECT_NE(md.find("failed: exit code 1"), std::string::npos) << md;
  const std::string csv = accuracy_csv(rs);
  EXPECT_NE(csv.find("a,,0,0,0,0,cracks,150,0.25,"), std::string::npos) << csv;
}

TEST(Accuracy, EveryGroupStartsWithItsReference) {
  for (bool quick : {false, true}) {
    AccuracyOptions o;
    o.out = "/tmp/acc";
    o.quick = quick;
    const std::vector<AccuracyCase> cs = accuracy_cases(o);
    ASSERT_FALSE(cs.empty());
    std::string group;
    for (const AccuracyCase& c : cs) {
      EXPECT_EQ(c.reference, c.group != group) << c.group << " " << c.value;
      group = c.group;
    }
    EXPECT_EQ(cs.front().scene, "collision");
  }
}

// --seeds N: seed 1 runs as today; seed 2 sets its seed and caches its own specimen, in
// every group the quick cases have (the ucs specimen, the cut's block, the disc-size groups
// that make their own specimen).
TEST(Accuracy, OtherSeedsSetTheSeedAndTheirOwnSpecimenFile) {
  AccuracyOptions o;
  o.out = "/tmp/acc";
  o.quick = true;
  for (const AccuracyCase& c : accuracy_cases(o)) {
    EXPECT_EQ(accuracy_seed_sets(c, 1), c.sets);
    if (c.scene == "collision") continue;
    const std::vector<std::string> s2 = accuracy_seed_sets(c, 2);
    EXPECT_EQ(std::count(s2.begin(), s2.end(), "seed=2"), 1) << c.group;
    EXPECT_EQ(std::count(s2.begin(), s2.end(), "seed=1"), 0) << c.group;
    for (const std::string& kv : s2) {
      if (kv.find("specimen") != std::string::npos && kv.find(".txt") != std::string::npos) {
        EXPECT_NE(kv.find("-s2.txt"), std::string::npos) << kv;
      }
    }
  }
  o.groups = {"cut dt"};
  const std::vector<AccuracyCase> only = accuracy_cases(o);
  ASSERT_EQ(only.size(), 3u);
  EXPECT_TRUE(only.front().reference);
  o.groups = {"no such group"};
  EXPECT_THROW(accuracy_cases(o), std::runtime_error);
}

namespace {

std::vector<AccuracyResult> seeds_of(const std::string& group, bool reference,
                                     const std::vector<double>& cracks) {
  std::vector<AccuracyResult> runs;
  for (double q : cracks) {
    runs.push_back(result(group, reference, q));
    runs.back().wall_s = q / 100;
  }
  return runs;
}

}  // namespace

// Two seeds a setting: the means, their t intervals (t_0.975,1 = 12.7 for two seeds), the
// difference of means against the reference with a bootstrap interval, the seeds' own rows.
TEST(Accuracy, SeveralSeedsGiveMeansIntervalsAndDifferences) {
  std::vector<AccuracyResult> rs = {combine_seeds(seeds_of("a", true, {190, 210}), {1, 2}),
                                    combine_seeds(seeds_of("a", false, {140, 160}), {1, 2})};
  std::vector<AccuracyResult> bad = seeds_of("a", false, {100, 0});
  bad[1].failure = "exit code 1";
  rs.push_back(combine_seeds(bad, {1, 2}));
  compute_accuracy_errors(rs);
  const AccuracyResult& r = rs[1];
  EXPECT_EQ(r.seed_ids, std::vector<int>({1, 2}));
  EXPECT_DOUBLE_EQ(r.q.at("cracks"), 150.0);
  EXPECT_DOUBLE_EQ(r.wall_s, 1.5);  // the seeds' mean
  const double half = 12.706205 * std::sqrt(200.0) / std::sqrt(2.0);
  EXPECT_NEAR(r.ci.at("cracks").lo, 150 - half, 1e-3);
  EXPECT_NEAR(r.ci.at("cracks").hi, 150 + half, 1e-3);
  EXPECT_DOUBLE_EQ(r.err.at("cracks"), 0.25);
  const Effect& d = r.diff.at("cracks");
  EXPECT_DOUBLE_EQ(d.diff, -50.0);
  EXPECT_DOUBLE_EQ(d.rel, -0.25);
  EXPECT_TRUE(d.diff_ci.contains(-50.0));
  EXPECT_LT(d.diff_ci.hi, 0);  // the seeds' scatter (+-10) is far smaller than the change
  EXPECT_EQ(rs[0].diff.count("cracks"), 0u);         // the reference against itself: nothing
  EXPECT_EQ(rs[2].seed_ids, std::vector<int>({1}));  // the failed seed is left out...
  EXPECT_EQ(rs[2].failure, "seed 2: exit code 1");   // ...and named
  EXPECT_EQ(rs[2].diff.count("cracks"), 0u);
  const std::string md = accuracy_markdown(rs, true);
  EXPECT_NE(md.find("| 2 | 1.5 |"), std::string::npos) << md;
  EXPECT_NE(md.find("cracks 150 [" + format_g(150 - half, 3) + ", " + format_g(150 + half, 3) +
                    "] (25%; -25 % ["),
            std::string::npos)
      << md;
  const std::string csv = accuracy_csv(rs);
  EXPECT_NE(csv.find("a,,0,0,1.5,0,cracks,150,0.25,2," + format_g(150 - half, 6) + "," +
                     format_g(150 + half, 6) + ",-50,"),
            std::string::npos)
      << csv;
  const std::string seeds = accuracy_seeds_csv(rs);
  EXPECT_NE(seeds.find("a,,0,0,2,1.6,cracks,160\n"), std::string::npos) << seeds;
}

TEST(ReproduceReport, HtmlHasTablesHeadingsAndEmbeddedImages) {
  const std::string dir = ::testing::TempDir() + "rockcut_report_html_" + std::to_string(getpid());
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/a.png", std::ios::binary) << "abc";
  std::ofstream(dir + "/b.png", std::ios::binary) << "ab";
  const std::string html = report_html(
      "# Title\n\n## Part\n\n| x | y |\n|---|---|\n| 1 | 2 |\n\ntext\n![a](a.png)\n![b](b.png)\n",
      dir);
  EXPECT_NE(html.find("<h1>Title</h1>"), std::string::npos);
  EXPECT_NE(html.find("<h2>Part</h2>"), std::string::npos);
  EXPECT_NE(html.find("<table><tr><td> x </td><td> y </td></tr>\n<tr><td> 1 </td><td> 2 </td>"),
            std::string::npos)
      << html;
  EXPECT_EQ(html.find("---"), std::string::npos);  // the separator row is dropped
  EXPECT_NE(html.find("<p>text</p>"), std::string::npos);
  EXPECT_NE(html.find("data:image/png;base64,YWJj\""), std::string::npos);  // "abc"
  EXPECT_NE(html.find("data:image/png;base64,YWI=\""), std::string::npos);  // "ab"
  std::filesystem::remove_all(dir);
}

TEST(ReproduceReport, CutTableSaysWhenTheCutFailed) {
  EXPECT_NE(cut_markdown(nlohmann::json{}).find("failed"), std::string::npos);
  nlohmann::json s = {{"cracks", {{"tensile", 120}, {"shear", 30}}},
                      {"main_chip_length_mm", 4.5},
                      {"outlined_chip_length_mm", 21.0},
                      {"peak_cutting_force_N", 1.6e6},
                      {"peak_penetration_mm", 0.45},
                      {"specific_energy", {{"crack_proxy_per_mm2", 9.8}}},
                      {"analytical", nlohmann::json::object()}};
  const std::string md = cut_markdown(s);
  EXPECT_NE(md.find("| tensile / shear microcracks | 120 / 30 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| peak cutting force [kN/m] | 1.6e+03 at 0.45 mm"), std::string::npos) << md;
  EXPECT_NE(md.find("n/S = 9.8 per mm^2"), std::string::npos) << md;
}
