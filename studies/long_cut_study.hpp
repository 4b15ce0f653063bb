// rockcut: the linear cutting test over seeds: one long-cut scene run for N seeds, and
// its observables (mean force, mean peak, peak-to-mean, chips, specific energy) as means
// with 95 % bootstrap intervals, beside Evans' and Nishimatsu's forces.
#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "analysis/ensemble_stats.hpp"
#include "studies/sweep.hpp"

namespace rockcut {

struct LongCutMetric {
  std::string key;            // flattened summary key, or a ratio's name
  std::string label;          // table column
  std::vector<double> seeds;  // one value per seed that has it
  double mean = 0, sd = 0;
  Interval ci;  // 95 % percentile bootstrap of the mean over the seeds
};

struct LongCutStudy {
  std::vector<LongCutMetric> metrics;
  int seeds = 0;                                 // asked for
  std::vector<int> seeds_done;                   // the seeds whose summary was read
  double evans_per_m = 0, nishimatsu_per_m = 0;  // [N/m], from the runs' summaries
  SweepResult sweep;
  double seconds = 0;
};

// The metrics of the seeds' summaries (one JSON per seed, in seed order); the analytical
// forces come from the first; ratios to them are per seed. Throws std::runtime_error when
// the summaries disagree on the analytical forces (they are not one scene).
LongCutStudy long_cut_stats(const std::vector<nlohmann::json>& summaries,
                            const std::vector<int>& seeds, const BootstrapOptions& o = {});

// Runs seeds 1..N of `scene` (with `sets`) into out_dir/runs/s<N>, then writes
// out_dir/long_cut.json and long_cut.md (and sweep.csv).
LongCutStudy run_long_cut_study(const std::string& out_dir, const std::string& scene, int seeds,
                                const std::vector<std::string>& sets, SweepOptions o);

std::string long_cut_markdown(const LongCutStudy& s);
nlohmann::json long_cut_json(const LongCutStudy& s);

// scenes/cut-long.toml of the working folder, else of the source tree.
std::string default_long_cut_scene();

}  // namespace rockcut
