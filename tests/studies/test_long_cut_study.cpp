// rockcut: the long-cut study's statistics on summaries whose means are known.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "studies/long_cut_study.hpp"

using namespace rockcut;

namespace {

nlohmann::json summary(double mean_force, double peak, int chips, double evans = 2e5) {
  return {
      {"long_cut", {{"mean_force_N", mean_force}, {"mean_peak_force_N", peak}, {"chips", chips}}},
      {"analytical", {{"evans_N_per_m", evans}, {"nishimatsu_N_per_m", 4e5}}}};
}

const LongCutMetric& metric(const LongCutStudy& s, const std::string& key) {
  for (const auto& m : s.metrics)
    if (m.key == key) return m;
  throw std::runtime_error("no metric " + key);
}

}  // namespace

TEST(LongCutStudy, MeansIntervalsAndRatiosToTheAnalyticalForces) {
  const std::vector<nlohmann::json> s = {summary(1e5, 3e5, 3), summary(2e5, 4e5, 4),
                                         summary(3e5, 5e5, 5), summary(2e5, 4e5, 4)};
  const LongCutStudy r = long_cut_stats(s, {1, 2, 3, 4});
  const LongCutMetric& f = metric(r, "long_cut.mean_force_N");
  ASSERT_EQ(f.seeds.size(), 4u);
  EXPECT_DOUBLE_EQ(f.mean, 2e5);
  EXPECT_NEAR(f.sd, std::sqrt(2e10 / 3), 1e-6);  // deviations -1, 0, 1, 0 (x 1e5)
  // A bootstrap mean of four seeds lies between their extremes, and the interval holds it.
  EXPECT_TRUE(f.ci.contains(f.mean));
  EXPECT_GE(f.ci.lo, 1e5);
  EXPECT_LE(f.ci.hi, 3e5);
  EXPECT_LT(f.ci.lo, f.ci.hi);
  EXPECT_DOUBLE_EQ(metric(r, "mean_force_over_evans").mean, 1.0);
  EXPECT_DOUBLE_EQ(metric(r, "mean_peak_over_nishimatsu").mean, 1.0);
  EXPECT_DOUBLE_EQ(metric(r, "long_cut.chips").mean, 4.0);
  // A key no summary has gives no seeds, not a zero.
  EXPECT_TRUE(metric(r, "cracks.total").seeds.empty());
  const nlohmann::json j = long_cut_json(r);
  EXPECT_EQ(j["metrics"]["long_cut.mean_force_N"]["n"], 4);
  EXPECT_TRUE(j["metrics"]["cracks.total"]["mean"].is_null());
  EXPECT_NE(long_cut_markdown(r).find("| mean Fc / Evans | 1 |"), std::string::npos)
      << long_cut_markdown(r);
}

TEST(LongCutStudy, SummariesOfDifferentRocksAreRefused) {
  EXPECT_THROW(long_cut_stats({summary(1e5, 2e5, 3), summary(1e5, 2e5, 3, 3e5)}, {1, 2}),
               std::runtime_error);
  // A rock without calibrated strengths has no estimate in any summary: not a mismatch,
  // and no ratio to it.
  nlohmann::json a = summary(1e5, 2e5, 3), b = summary(2e5, 2e5, 3);
  a.erase("analytical"), b.erase("analytical");
  const LongCutStudy r = long_cut_stats({a, b}, {1, 2});
  EXPECT_DOUBLE_EQ(metric(r, "long_cut.mean_force_N").mean, 1.5e5);
  EXPECT_TRUE(metric(r, "mean_force_over_evans").seeds.empty());
}

TEST(LongCutStudy, EffectAgainstAReferenceStudyAndItsJsonRoundTrip) {
  const LongCutStudy ref = long_cut_stats(
      {summary(1.0e5, 3e5, 3), summary(1.1e5, 3e5, 4), summary(0.9e5, 3e5, 5)}, {1, 2, 3});
  const LongCutStudy other = long_cut_stats(
      {summary(2.0e5, 3e5, 3), summary(2.1e5, 3e5, 4), summary(1.9e5, 3e5, 5)}, {1, 2, 3});
  // Through the file, as --against reads it: the seeds' values come back exactly.
  const std::string path = ::testing::TempDir() + "rockcut_long_cut_ref.json";
  std::ofstream(path) << long_cut_json(ref).dump(2);
  const LongCutStudy back = read_long_cut_json(path);
  EXPECT_EQ(metric(back, "long_cut.mean_force_N").seeds,
            metric(ref, "long_cut.mean_force_N").seeds);
  const auto eff = long_cut_effects(back, other);
  const LongCutEffect* f = nullptr;
  const LongCutEffect* chips = nullptr;
  for (const auto& e : eff) {
    if (e.key == "long_cut.mean_force_N") f = &e;
    if (e.key == "long_cut.chips") chips = &e;
  }
  ASSERT_TRUE(f && chips);
  // Every resample of "other" exceeds every resample of "ref": the force doubles, surely.
  EXPECT_NEAR(f->effect.rel, 1.0, 1e-12);
  EXPECT_GT(f->effect.diff_ci.lo, 0.0);
  EXPECT_EQ(verdict_text(f->effect), "grows");
  EXPECT_NEAR(chips->effect.diff, 0.0, 1e-12);  // the same chips: no change
  std::ofstream(path) << "{\"seeds_asked\": 3}";
  EXPECT_THROW(read_long_cut_json(path), std::runtime_error);
  std::remove(path.c_str());
}
