// rockcut: trend checks of the studies against the paper, and their tables.
#pragma once
#include <string>
#include <vector>

#include "studies/report_study.hpp"

namespace rockcut {

// A trend is reproduced when the bootstrap interval of its effect excludes 0 on the
// paper's side (verdict "grows" or "falls" as the paper says) and, for the corner radius,
// the rank check passes too (Spearman rho of the four case means with r >= 0.8).
struct TrendCheck {
  std::string statement;  // the paper's claim
  bool reproduced = false;
  std::string evidence;  // the numbers and the criterion
  std::string key;       // the metric
  std::string contrast;  // the effect's two groups, "r=0 -> r=3" or "hard (3-5) -> soft (1-2)"
  int expected = 0;      // the paper's direction of the effect: +1 grows, -1 falls
  Effect effect;         // percentile bootstrap over the seeds (analysis/ensemble_stats.hpp)
  int seeds = 0;         // seeds run per case
  bool rank_ok = true;   // the rank check (corner radius only)
  std::string rank;      // its numbers; empty where there is none
};
// Corner radius: crushing zone, radial cracks, fragments, main chip, n/S against r; the
// effect is the r = 0 -> r = 3 change.
std::vector<TrendCheck> corner_radius_trends(const StudyStats& s, const BootstrapOptions& o = {});
// Rock strength: soft rocks (1, 2) against medium-hard and hard (3, 4, 5); the effect is
// soft - hard, relative to hard.
std::vector<TrendCheck> rock_strength_trends(const StudyStats& s, const BootstrapOptions& o = {});
// The trend's effect as JSON (table.json): the change with its interval, seeds, verdict.
nlohmann::json trend_json(const TrendCheck& t);

// DIR/table.csv and DIR/table.json; the Markdown table (beside Table 3 for corner-radius).
void write_study_tables(const StudyStats& s, const std::vector<TrendCheck>& trends,
                        const std::string& dir);
// "Similar rocks (...): rock1, rock2, rock4. ..." for the cases whose tn/kn, ts/tn, kn/ks
// and friction agree within 5 %; empty when none do (or the runs do not record them).
std::string similar_rocks_note(const StudyStats& s);
std::string study_markdown(const StudyStats& s, const std::vector<TrendCheck>& trends);
std::string trends_markdown(const std::vector<TrendCheck>& trends);

}  // namespace rockcut
