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

// One metric's change from a reference study (another scene, pick or rock) to this one.
struct LongCutEffect {
  std::string key, label;
  Effect effect;  // other = this study, ref = the reference (analysis/ensemble_stats.hpp)
};

struct LongCutStudy {
  std::vector<LongCutMetric> metrics;
  std::string against;                           // the reference study's folder; "" for none
  std::vector<LongCutEffect> effects;            // against it, per compared metric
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

// The change of each compared metric from `ref` (e.g. a sharp pick) to `s`, with its
// bootstrap interval over the seeds and its verdict.
std::vector<LongCutEffect> long_cut_effects(const LongCutStudy& ref, const LongCutStudy& s,
                                            const BootstrapOptions& o = {});
// A finished study's metrics and seeds as long_cut.json holds them (for --against).
LongCutStudy read_long_cut_json(const std::string& path);

// Runs seeds 1..N of `scene` (with `sets`) into out_dir/runs/s<N>, then writes
// out_dir/long_cut.json and long_cut.md (and sweep.csv). With `against` (a folder of an
// earlier long-cut study), also the change of each metric from that study to this one.
// Stopped by a signal (sweep.stopped), it writes no table and removes an earlier one.
LongCutStudy run_long_cut_study(const std::string& out_dir, const std::string& scene, int seeds,
                                const std::vector<std::string>& sets, SweepOptions o,
                                const std::string& against = "");

std::string long_cut_markdown(const LongCutStudy& s);
nlohmann::json long_cut_json(const LongCutStudy& s);

// scenes/cut-long.toml of the working folder, else of the source tree.
std::string default_long_cut_scene();

}  // namespace rockcut
