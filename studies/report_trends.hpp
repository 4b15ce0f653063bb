// rockcut: trend checks of the studies against the paper, and their tables.
#pragma once
#include <string>
#include <vector>

#include "studies/report_study.hpp"

namespace rockcut {

struct TrendCheck {
  std::string statement;  // the paper's claim
  bool reproduced = false;
  std::string evidence;  // the numbers and the criterion
};
// Corner radius: crushing zone, radial cracks, fragments, main chip, n/S against r.
std::vector<TrendCheck> corner_radius_trends(const StudyStats& s);
// Rock strength: soft rocks (1, 2) against medium-hard and hard (3, 4, 5).
std::vector<TrendCheck> rock_strength_trends(const StudyStats& s);

// DIR/table.csv and DIR/table.json; the Markdown table (beside Table 3 for corner-radius).
void write_study_tables(const StudyStats& s, const std::vector<TrendCheck>& trends,
                        const std::string& dir);
// "Similar rocks (...): rock1, rock2, rock4. ..." for the cases whose tn/kn, ts/tn, kn/ks
// and friction agree within 5 %; empty when none do (or the runs do not record them).
std::string similar_rocks_note(const StudyStats& s);
std::string study_markdown(const StudyStats& s, const std::vector<TrendCheck>& trends);
std::string trends_markdown(const std::vector<TrendCheck>& trends);

}  // namespace rockcut
