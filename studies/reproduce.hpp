// rockcut: the paper's study end to end (`rockcut reproduce`): Table 2, a UCS test and
// the default cut run as child processes of this binary, the corner-radius and
// rock-strength studies, then DIR/report.md and DIR/report.html (images embedded), with
// every trend marked, run times and provenance.
#pragma once
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "studies/long_cut_study.hpp"
#include "studies/named_study.hpp"

namespace rockcut {

struct ReproduceOptions {
  std::string out;
  bool quick = false;
  int seeds = 0, jobs = 0;  // 0: 3 seeds (1 with quick), one job per core
  int long_cut_seeds = -1;  // seeds of the long cut; -1: the default (see reproduce.cpp)
};

// Draws a finished study's figures into its folder (render/ does; tools/ passes it in).
using StudyFigures = std::function<void(const StudyRun& run, const std::string& dir)>;

// Runs everything and writes the report. Returns the exit status: 0, 1 when the UCS
// test or the cut failed, 128 + the signal when a SIGINT/SIGTERM stopped it.
int reproduce(const ReproduceOptions& a, const StudyFigures& figures);

// The report's parts (tested on their own).
std::string table2_markdown();
std::string cut_markdown(const nlohmann::json& summary);  // an empty summary: the cut failed
// Markdown with ![..](file) lines -> minimal self-contained HTML, images read from dir.
std::string report_html(const std::string& md, const std::string& dir);

}  // namespace rockcut
