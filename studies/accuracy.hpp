// rockcut: accuracy against run time (`rockcut accuracy`, docs/findings/accuracy.md).
// For each knob that trades accuracy for speed (timestep safety factor, pick speed,
// platen speed, disc size), the error of reference quantities against the wall time the
// run costs. The two-disc collision runs in-process against its analytical contact
// time; the UCS and cut cases run as child processes of this binary (`run SCENE ...
// --quiet --threads 1`) and are compared with the slowest/finest case of their group.
#pragma once
#include <cstdio>
#include <map>
#include <string>
#include <vector>

namespace rockcut {

struct AccuracyOptions {
  std::string out, material = "rock5", scenes = "scenes";
  bool quick = false;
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
  std::map<std::string, double> q;    // measured quantities
  std::map<std::string, double> err;  // relative error against the reference
  std::string failure;
};

struct AccuracyRun {
  std::vector<AccuracyResult> results;
  double seconds = 0;
  int stop_signal = 0;  // a SIGINT/SIGTERM stopped it before every case ran
};

// The cases of the full run or of --quick.
std::vector<AccuracyCase> accuracy_cases(const AccuracyOptions& a);

// Runs every case (a line per case on `log`), computes the errors and writes
// DIR/accuracy.csv and DIR/accuracy.md. A stop signal ends it after the running case.
AccuracyRun run_accuracy(const AccuracyOptions& a, std::FILE* log);

// Relative errors against the group's reference (absolute when the reference is 0).
void compute_accuracy_errors(std::vector<AccuracyResult>& rs);

std::string accuracy_csv(const std::vector<AccuracyResult>& rs);
std::string accuracy_markdown(const std::vector<AccuracyResult>& rs, bool quick);

}  // namespace rockcut
