// rockcut: a whole named study (corner-radius or rock-strength): materials, sweep,
// statistics, trends and tables in one call, for `rockcut study` and `reproduce`.
#pragma once
#include <string>
#include <vector>

#include "studies/report_study.hpp"
#include "studies/report_trends.hpp"
#include "studies/sweep_run.hpp"

namespace rockcut {

// A whole study: materials, sweep, statistics, trends, tables in out_dir.
struct StudyRun {
  StudyStats stats;
  std::vector<TrendCheck> trends;
  SweepResult sweep;
  std::string note;    // e.g. provisional materials
  double seconds = 0;  // wall time of the whole study
};
// material_suffix picks rockN<suffix> (e.g. "-fine"); those must all exist. A study
// stopped by a signal (sweep.stopped) writes no table: it removes an earlier run's tables
// and figures from out_dir and leaves stats and trends empty.
StudyRun run_named_study(const std::string& kind, const std::string& out_dir,
                         const std::string& scene, int seeds, bool quick,
                         const std::vector<std::string>& sets, SweepOptions o,
                         const std::string& material_suffix = "");

// scenes/cut.toml of the working folder, else of the source tree.
std::string default_cut_scene();

}  // namespace rockcut
