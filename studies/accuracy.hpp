// rockcut: accuracy against run time (`rockcut accuracy`, docs/findings/accuracy.md).
// For each knob that trades accuracy for speed (timestep safety factor, pick speed,
// platen speed, disc size), the error of reference quantities against the wall time the
// run costs. The two-disc collision runs in-process against its analytical contact
// time; the UCS and cut cases run as child processes of this binary (`run SCENE ...
// --quiet --threads 1`) and are compared with the slowest/finest case of their group.
// With --seeds N every UCS and cut setting runs N specimen seeds, and the report gives the
// ensemble mean with its 95 % interval and the error as a difference of means with its
// bootstrap interval, so that an error below the seeds' scatter reads as such.
#pragma once
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "analysis/ensemble_stats.hpp"

namespace rockcut {

struct AccuracyOptions {
  std::string out, material = "rock5", scenes = "scenes";
  bool quick = false;
  int seeds = 1;                    // specimen seeds per setting (the collision has none)
  int jobs = 1;                     // runs at once, each a one-thread child process
  std::vector<std::string> groups;  // run only these groups; empty: all
};

// One run: a knob value within a group; the group's reference is its slowest/finest run.
struct AccuracyCase {
  std::string group, knob;
  double value = 0;
  std::string scene;              // "collision" (in-process), "ucs" or "cut"
  std::vector<std::string> sets;  // scene overrides
  bool reference = false;
};

struct AccuracyResult {
  AccuracyCase c;
  double wall_s = 0;     // the scene loop (summary.json wall_time_s), or the in-process run
  double process_s = 0;  // the whole child process: specimen generation and output included
  std::map<std::string, double> q;    // measured quantities (the mean over the seeds)
  std::map<std::string, double> err;  // relative error of q against the reference's
  std::string failure;
  bool reused = false;  // a run finished before (its folder's marker): read, not run again
  // Over the seeds (empty for a single run made by hand): wall_s and process_s are the
  // seeds' means, seed_wall_s each seed's loop time.
  std::vector<int> seed_ids;
  std::vector<double> seed_wall_s;
  std::map<std::string, std::vector<double>> per_seed;  // per quantity, in seed_ids' order
  std::map<std::string, Interval> ci;  // the mean's 95 % t interval (two seeds or more)
  std::map<std::string, Effect> diff;  // q - the reference's q, bootstrap over the seeds
};

struct AccuracyRun {
  std::vector<AccuracyResult> results;  // one per setting
  int runs = 0;                         // the runs behind them (settings x seeds)
  int tasks = 0;                        // the runs asked for
  double seconds = 0;
  // A SIGINT/SIGTERM stopped it before every run ended: then results is empty, `runs`
  // counts the runs that finished, and no table was written (an earlier one removed).
  int stop_signal = 0;
};

// The cases of the full run or of --quick (only a.groups' when given; throws on a name
// that is no group).
std::vector<AccuracyCase> accuracy_cases(const AccuracyOptions& a);
// The scene overrides of a case's run with specimen seed `seed`: seed 1 is the case's own;
// another seed sets `seed` and gives a cached specimen file its own name (-sN).
std::vector<std::string> accuracy_seed_sets(const AccuracyCase& c, int seed);
// One setting from its seeds' runs (same case, in seed order): the quantities' means, the
// seeds' values and times; a failed seed is named in failure and left out of the means.
AccuracyResult combine_seeds(const std::vector<AccuracyResult>& runs,
                             const std::vector<int>& seeds);

// Runs every case and seed (a line per run on `log`), computes the errors and writes
// DIR/accuracy.csv, DIR/accuracy_seeds.csv and DIR/accuracy.md, `jobs` runs at a time. A
// stop signal ends it after the running runs. Seed 1 of case K runs in DIR/caseK, seed N
// in DIR/caseK-sN; a run that finished before with the same arguments is reused, so a
// killed study resumes.
AccuracyRun run_accuracy(const AccuracyOptions& a, std::FILE* log);

// Relative errors against the group's reference (absolute when the reference is 0); with
// seeds, the intervals of the means and the differences against the reference.
void compute_accuracy_errors(std::vector<AccuracyResult>& rs, const BootstrapOptions& o = {});

std::string accuracy_csv(const std::vector<AccuracyResult>& rs);
// A row per setting, seed and quantity (DIR/accuracy_seeds.csv).
std::string accuracy_seeds_csv(const std::vector<AccuracyResult>& rs);
// jobs > 1: the runs shared the machine that many at a time (their times say so).
std::string accuracy_markdown(const std::vector<AccuracyResult>& rs, bool quick, int jobs = 1);

}  // namespace rockcut
