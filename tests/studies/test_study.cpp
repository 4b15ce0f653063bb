// The studies' rock list: the shipped rocks by name, a named variant set
// (--material-suffix), and a clear error when a variant is missing.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "studies/report_trends.hpp"

namespace fs = std::filesystem;
using namespace rockcut;

TEST(StudyMaterials, SuffixPicksTheVariantOfEveryRock) {
  const std::string dir = fs::temp_directory_path() / "rockcut_study_materials";
  std::string note = "unset";
  const auto plain = rock_materials(dir, &note);
  ASSERT_EQ(plain.size(), 5u);
  EXPECT_TRUE(note.empty()) << note;  // the shipped rocks, not provisional ones
  const auto fine = rock_materials(dir, &note, "-fine");
  ASSERT_EQ(fine.size(), 5u);
  for (int k = 0; k < 5; ++k) {
    EXPECT_EQ(fs::path(plain[k]).filename(), "rock" + std::to_string(k + 1) + ".toml");
    EXPECT_EQ(fs::path(fine[k]).filename(), "rock" + std::to_string(k + 1) + "-fine.toml");
  }
}

TEST(StudyMaterials, MissingVariantIsAnErrorNamingIt) {
  try {
    (void)rock_materials(fs::temp_directory_path() / "rockcut_study_materials", nullptr, "-nosuch");
    ADD_FAILURE() << "a missing variant was accepted";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("rock1-nosuch"), std::string::npos) << e.what();
  }
}

// A --set of a column the study table holds shows in the table (sweep.csv records what
// ran); setting what the study varies, the seed or the shared specimen is refused.
TEST(StudyTable, SetOfATableColumnReplacesItAndTheVariedOnesAreRefused) {
  StudySpec cr = corner_radius_study("scenes/cut.toml", "materials/rock5.toml", 2, true);
  cr.sets.push_back("material=materials/rock5-pb.toml");
  cr.sets.push_back("block.width_mm=40");
  const SweepTable t = study_table(cr, "/tmp/rockcut_study_table");
  ASSERT_EQ(t.rows.size(), 8u);
  const size_t mcol = std::find(t.columns.begin(), t.columns.end(), "material") - t.columns.begin();
  ASSERT_LT(mcol, t.columns.size());
  for (const SweepRow& row : t.rows) {
    EXPECT_EQ(row.cells[mcol], "materials/rock5-pb.toml") << row.name;
    int material_sets = 0;
    for (const auto& kv : row.sets)
      if (kv.first == "material") {
        ++material_sets;
        EXPECT_EQ(kv.second, "materials/rock5-pb.toml");
      }
    EXPECT_EQ(material_sets, 1) << row.name;
    EXPECT_EQ(row.sets.back(), std::make_pair(std::string("block.width_mm"), std::string("40")));
  }
  auto refused = [](StudySpec s, const std::string& kv, const std::string& says) {
    s.sets.push_back(kv);
    try {
      (void)study_table(s, "/tmp/rockcut_study_table");
      ADD_FAILURE() << kv << " was accepted";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
    }
  };
  StudySpec base = corner_radius_study("scenes/cut.toml", "materials/rock5.toml", 2, true);
  refused(base, "pick.corner_radius_mm=1", "pick.corner_radius_mm");
  refused(base, "seed=4", "seed");
  refused(base, "block.specimen_file=x.txt", "block.specimen_file");
  const std::vector<std::string> rocks(5, "materials/rock5.toml");
  refused(rock_strength_study("scenes/cut.toml", rocks, 2, true), "material=rock5-pb",
          "--material-suffix");
}

namespace {

// n values with exactly the given mean and sample standard deviation (n >= 2).
std::vector<double> seeds_with(double mean, double sd, int n) {
  std::vector<double> v;
  const double scale = std::sqrt(double(n) * (n + 1) / 12.0);  // sd of 0, 1, .., n-1
  for (int k = 0; k < n; ++k) v.push_back(mean + sd * (k - 0.5 * (n - 1)) / scale);
  return v;
}

// Five rock cases (or four radii) whose every metric has the given means, one sd, n seeds;
// the pooled metric's seeds cut 1 mm2 each, so that it pools to the same mean.
StudyStats cases_with(const std::vector<double>& means, double sd, int n, bool radii) {
  StudyStats s;
  s.spec.seeds = n;
  for (size_t k = 0; k < means.size(); ++k) {
    CaseStats c;
    c.c.rock = radii ? 5 : int(k) + 1;
    c.c.corner_radius_mm = radii ? double(k) : 2.0;
    for (size_t q = 0; q < study_metrics().size(); ++q) {
      c.m.push_back(MeanSd{means[k], sd, n});
      const bool pooled = q == metric_index(kPooledCrackProxy);
      c.seeds.push_back({seeds_with(means[k], sd, n),
                         pooled ? std::vector<double>(n, 1.0) : std::vector<double>{}});
    }
    s.cases.push_back(c);
  }
  return s;
}

}  // namespace

TEST(StudyTrends, SoftAgainstHardNeedsAnIntervalClearOfZero) {
  // Soft rocks (1, 2) with fewer cracks and a larger crushing zone... by a hair:
  // cracks 172 against 174 with per-case sd 80 over 5 seeds is noise.
  const auto noisy = rock_strength_trends(cases_with({171, 173, 174, 174, 174}, 80, 5, false));
  ASSERT_EQ(noisy.size(), 2u);
  EXPECT_FALSE(noisy[0].reproduced) << noisy[0].evidence;
  // The same means with a tiny scatter: the damage trend holds (soft less), and the
  // crushing-zone trend (soft larger) does not, as the means say.
  const auto clear = rock_strength_trends(cases_with({171, 173, 174, 174, 174}, 0.1, 5, false));
  EXPECT_TRUE(clear[0].reproduced) << clear[0].evidence;
  EXPECT_FALSE(clear[1].reproduced) << clear[1].evidence;
  // soft - hard: 172 - 174 relative to the hard rocks' 174.
  const Effect& e = clear[0].effect;
  EXPECT_DOUBLE_EQ(e.ref, 174.0);
  EXPECT_DOUBLE_EQ(e.other, 172.0);
  EXPECT_NEAR(e.rel, -2.0 / 174.0, 1e-12);
  EXPECT_EQ(e.verdict, Verdict::kFalls);
  EXPECT_LT(e.diff_ci.hi, 0);
  EXPECT_EQ(e.n_ref, 5);
  EXPECT_EQ(noisy[0].effect.verdict, Verdict::kUnresolved);
  EXPECT_GT(noisy[0].effect.seeds_needed, 1000);  // sd 80 against a difference of 2
}

TEST(StudyTrends, GrowthWithRadiusNeedsRankOrderAndAnInterval) {
  const auto grows = corner_radius_trends(cases_with({10, 12, 14, 16}, 1, 5, true));
  ASSERT_EQ(grows.size(), 8u);
  EXPECT_TRUE(grows[0].reproduced) << grows[0].evidence;   // crushing zone grows
  EXPECT_TRUE(grows[2].reproduced) << grows[2].evidence;   // and the radial branches
  EXPECT_FALSE(grows[4].reproduced) << grows[4].evidence;  // so the chip does not shrink
  const auto noisy = corner_radius_trends(cases_with({10, 12, 14, 16}, 20, 5, true));
  EXPECT_FALSE(noisy[0].reproduced) << noisy[0].evidence;
  const auto unordered = corner_radius_trends(cases_with({10, 16, 12, 14}, 0.1, 5, true));
  EXPECT_FALSE(unordered[0].reproduced) << unordered[0].evidence;  // rho = 0.4
  EXPECT_EQ(unordered[0].effect.verdict, Verdict::kGrows);         // though the ends differ
  EXPECT_FALSE(unordered[0].rank_ok);
  const auto flat = corner_radius_trends(cases_with({10, 10, 10, 10}, 0.1, 5, true));
  EXPECT_FALSE(flat[0].reproduced);
  EXPECT_EQ(flat[0].effect.verdict, Verdict::kNoEffect);
}

// Every line gives the r = 0 -> 3 change with its interval, absolute and relative, the seeds
// run and needed, the verdict and the rank check; table.json the same as numbers.
TEST(StudyTrends, TrendLinesGiveTheEffectItsIntervalSeedsAndVerdict) {
  const auto grows = corner_radius_trends(cases_with({10, 12, 14, 16}, 1, 5, true));
  const Effect& e = grows[0].effect;
  EXPECT_DOUBLE_EQ(e.diff, 6.0);
  EXPECT_DOUBLE_EQ(e.rel, 0.6);
  EXPECT_GT(e.diff_ci.lo, 0);
  EXPECT_TRUE(e.diff_ci.contains(6.0));
  EXPECT_TRUE(e.rel_ci.contains(0.6));
  EXPECT_EQ(e.seeds_needed, seeds_for_power(1.0, 6.0));
  EXPECT_EQ(grows[0].contrast, "r=0 -> r=3");
  const std::string md = trends_markdown(grows);
  EXPECT_NE(md.find("| r=0 -> r=3 | +6 ["), std::string::npos) << md;
  EXPECT_NE(md.find("| +60 % ["), std::string::npos) << md;
  EXPECT_NE(md.find("| 5 / 2 | grows (paper: grows) | Spearman rho = 1 (needs >= 0.8): passes"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| grows (paper: falls) |"), std::string::npos) << md;  // the chip
  const nlohmann::json j = trend_json(grows[0]);
  EXPECT_EQ(j["seeds_run_per_case"], 5);
  EXPECT_EQ(j["verdict"], "grows");
  EXPECT_EQ(j["seeds_needed_80pct_power"], 2.0);
  EXPECT_DOUBLE_EQ(j["effect"]["diff_ci95"][0].get<double>(), e.diff_ci.lo);
  EXPECT_DOUBLE_EQ(j["effect"]["relative"].get<double>(), 0.6);
  EXPECT_TRUE(j["seeds_needed_80pct_power"].is_number());
  const auto flat = corner_radius_trends(cases_with({10, 10, 10, 10}, 0.1, 5, true));
  EXPECT_TRUE(trend_json(flat[0])["seeds_needed_80pct_power"].is_null());  // infinite
  EXPECT_NE(trends_markdown(flat).find("| 5 / ∞ | no effect larger than"), std::string::npos);
}

// The pooled n/S is resampled as (cracks, area) pairs: its effect is between pooled ratios
// (50 / 50 = 1 at r = 3), not between means of the cuts' ratios (8.04).
TEST(StudyTrends, PooledTrendComparesPooledRatios) {
  StudyStats s = cases_with({10, 10, 10, 10}, 0.1, 5, true);
  const size_t k = metric_index(kPooledCrackProxy);
  s.cases[0].seeds[k] = {{10, 10, 10, 10, 10}, {1, 1, 1, 1, 1}};
  s.cases[3].seeds[k] = {{10, 10, 10, 10, 10}, {1, 1, 1, 1, 46}};
  const TrendCheck t = corner_radius_trends(s).back();
  ASSERT_EQ(t.key, kPooledCrackProxy);
  EXPECT_DOUBLE_EQ(t.effect.ref, 10.0);
  EXPECT_DOUBLE_EQ(t.effect.other, 1.0);
  EXPECT_NEAR(t.effect.rel, -0.9, 1e-12);
}

// Sum over sum, where the mean of the cuts' ratios is ruled by the smallest area: two cuts
// of 10 cracks on 1 and 100 mm2 average 5.05 per mm2, and pool to 20 / 101.
TEST(StudyStats, PooledRatioIsSumOverSumWithTheCutsSpreadAboutIt) {
  const MeanSd even = pooled_ratio({10, 30}, {10, 10});
  EXPECT_EQ(even.n, 2);
  EXPECT_DOUBLE_EQ(even.mean, 2.0);
  EXPECT_NEAR(even.sd, std::sqrt(200.0) / 10.0,
              1e-12);  // residuals -10, +10 over a mean area of 10
  const MeanSd skewed = pooled_ratio({10, 10}, {1, 100});
  EXPECT_DOUBLE_EQ(skewed.mean, 20.0 / 101.0);
  EXPECT_EQ(pooled_ratio({5, 7}, {0, 0}).n, 0);  // no area at all: no value
  const MeanSd one = pooled_ratio({6}, {3});
  EXPECT_EQ(one.n, 1);
  EXPECT_DOUBLE_EQ(one.mean, 2.0);
  EXPECT_EQ(one.sd, 0.0);
}

// study_stats pairs each run's cracks with its own cut area, counts a run without a chip
// (S = 0) in the pool but not in the mean of ratios, and leaves out an interrupted run
// (and says so).
TEST(StudyStats, PoolsTheRunsSummaries) {
  const fs::path dir = fs::temp_directory_path() / "rockcut_study_pooled";
  fs::remove_all(dir);
  const StudySpec spec = corner_radius_study("scenes/cut.toml", "materials/rock5.toml", 4, true);
  const SweepTable t = study_table(spec, dir.string());
  SweepOptions o;
  o.out_dir = (dir / "runs").string();
  const double n[4] = {10, 40, 20, 99}, S[4] = {1, 10, 0, 1};
  for (int seed = 0; seed < 4; ++seed) {
    const std::string run = sweep_row_dir(o, t.rows[seed]);  // case r0
    fs::create_directories(run);
    std::ofstream(run + "/summary.json")
        << "{\"cracks\": {\"total\": " << n[seed] << "}, \"cut_area_mm2\": " << S[seed]
        << ", \"specific_energy\": {\"crack_proxy_per_mm2\": "
        << (S[seed] > 0 ? std::to_string(n[seed] / S[seed]) : "null") << "}"
        << (seed == 3 ? ", \"interrupted\": true" : "") << "}";
  }
  const StudyStats st = study_stats(spec, t, o);
  const MeanSd& pooled = stat(st.cases[0], kPooledCrackProxy);
  EXPECT_EQ(pooled.n, 3);
  EXPECT_DOUBLE_EQ(pooled.mean, 70.0 / 11.0);
  const MeanSd& mean = stat(st.cases[0], "specific_energy.crack_proxy_per_mm2");
  EXPECT_EQ(mean.n, 2);
  EXPECT_DOUBLE_EQ(mean.mean, 7.0);
  EXPECT_EQ(stat(st.cases[1], kPooledCrackProxy).n, 0);  // r1: no summaries
  // The seeds behind them, kept for the bootstrap: the pool's as pairs.
  EXPECT_EQ(seed_values(st.cases[0], kPooledCrackProxy).num, std::vector<double>({10, 40, 20}));
  EXPECT_EQ(seed_values(st.cases[0], kPooledCrackProxy).den, std::vector<double>({1, 10, 0}));
  EXPECT_EQ(seed_values(st.cases[0], "cracks.total").num, std::vector<double>({10, 40, 20}));
  EXPECT_FALSE(seed_values(st.cases[0], "cracks.total").pooled());
  // The table's first line says how many seeds each case holds, not only how many were asked.
  EXPECT_EQ(st.cases[0].runs_ok, 3);
  EXPECT_EQ(st.failed_runs, 1 + 3 * 4);
  const std::string md = study_markdown(st, {});
  EXPECT_NE(md.find("13 run(s) failed and are left out, so the cases hold r0 3, r1 0, r2 0, r3 0 "
                    "of 4 seeds."),
            std::string::npos)
      << md.substr(0, 300);
  fs::remove_all(dir);
}

TEST(StudyTrends, SimilarRocksAreNamed) {
  // The shipped rocks' groups: 1, 2 and 4 agree within 1 %, 3 is 7 % off in tn/kn, 5 far.
  const std::vector<double> tn_kn = {0.745, 0.742, 0.796, 0.741, 1.120}, ts_tn = {4, 4, 4, 4, 1.02};
  StudyStats s = cases_with({1, 1, 1, 1, 1}, 0, 5, false);
  const auto& metrics = study_metrics();
  for (size_t k = 0; k < 5; ++k) {
    s.cases[k].c.label = "rock" + std::to_string(k + 1);
    for (size_t q = 0; q < metrics.size(); ++q) {
      if (std::string(metrics[q].key) == "material.tn_over_kn_um") s.cases[k].m[q].mean = tn_kn[k];
      if (std::string(metrics[q].key) == "material.ts_over_tn") s.cases[k].m[q].mean = ts_tn[k];
    }
  }
  const std::string note = similar_rocks_note(s);
  EXPECT_NE(note.find("rock1, rock2, rock4."), std::string::npos) << note;
  EXPECT_EQ(note.find("rock3"), std::string::npos) << note;
  EXPECT_EQ(note.find("rock5"), std::string::npos) << note;
  for (size_t q = 0; q < metrics.size(); ++q)
    if (std::string(metrics[q].key) == "material.friction") s.cases[1].m[q].mean = 0.8;
  EXPECT_NE(similar_rocks_note(s).find("rock1, rock4."), std::string::npos)
      << "rock 2's friction differs now";
  for (size_t q = 0; q < metrics.size(); ++q)
    if (std::string(metrics[q].key) == "material.ts_over_tn")
      s.cases[1].m[q].mean = 2.0, s.cases[3].m[q].mean = 3.0;
  EXPECT_EQ(similar_rocks_note(s), "") << "rocks 1, 2, 4 differ in ts/tn now";
}

// bench/cut/single_draw.sh on made-up studies: a crushing zone that grows with r in every
// seed is always ordered; one equal in every run never is, and r = 3 never lies beyond r = 0.
TEST(SingleDraw, CountsOrderedDraws) {
  const fs::path dir = fs::temp_directory_path() / "rockcut_single_draw";
  fs::remove_all(dir);
  for (int r = 0; r <= 3; ++r)
    for (int seed = 1; seed <= 3; ++seed) {
      const fs::path run = dir / "runs" / ("r" + std::to_string(r) + "-s" + std::to_string(seed));
      fs::create_directories(run);
      std::ofstream(run / "summary.json") << "{\"crushing_zone_area_mm2\": " << 10 * r + seed
                                          << ", \"radial_cracks\": 2, \"fragments\": []}";
    }
  const std::string script = std::string(ROCKCUT_TEST_DATA) + "/../../bench/cut/single_draw.sh";
  FILE* f = popen(("bash " + script + " " + dir.string() + " 2000 2>&1").c_str(), "r");
  ASSERT_NE(f, nullptr);
  std::string out;
  char buf[512];
  while (fgets(buf, sizeof buf, f)) out += buf;
  ASSERT_EQ(pclose(f), 0) << out;
  EXPECT_NE(out.find("| crushing_zone_area_mm2 | grows | 1.000 | 1.000 |"), std::string::npos)
      << out;
  EXPECT_NE(out.find("| radial_cracks | grows | 0.000 | 0.000 |"), std::string::npos) << out;
  EXPECT_NE(out.find("| radial_branches | | n/a | n/a |"), std::string::npos) << out;
  fs::remove_all(dir);
}
