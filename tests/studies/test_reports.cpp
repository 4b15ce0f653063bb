// rockcut: the report code of `rockcut accuracy` and `rockcut reproduce`, on hand-made
// inputs: relative errors against each group's reference, the cases, the HTML report.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "studies/accuracy.hpp"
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
