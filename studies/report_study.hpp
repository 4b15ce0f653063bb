// rockcut: the paper's two studies (Sections 5 and 6) as sweeps over cases and seeds,
// their ensemble statistics (mean and standard deviation over seeds, and the seeds' own
// values for the bootstrap) and the trend checks against the paper, as tables (CSV, JSON,
// Markdown).
#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "analysis/ensemble_stats.hpp"
#include "studies/sweep.hpp"

namespace rockcut {

struct StudyCase {
  std::string label;  // folder stem and table label, e.g. "r0", "rock3"
  double corner_radius_mm = 2.0;
  int rock = 5;
  std::string material;  // name or path given to the cut
};

struct StudySpec {
  std::string kind;   // "corner-radius" or "rock-strength"
  std::string scene;  // cut scene file
  std::vector<StudyCase> cases;
  int seeds = 5;
  bool quick = false;
  std::vector<std::string> sets;  // key=value for every run (block size, ...)
};

// v with `prec` significant digits (printf %.*g): the number format of the tables.
std::string format_g(double v, int prec);

// The quick settings: small block, shallow cut, no movie (for tests and --quick).
std::vector<std::string> study_quick_sets();
// corner-radius: r = 0, 1, 2, 3 mm in `material` at 2 mm penetration.
// rock-strength: materials[0..4] (rocks 1..5), r = 2 mm, 2 mm penetration.
StudySpec corner_radius_study(const std::string& scene, const std::string& material, int seeds,
                              bool quick);
StudySpec rock_strength_study(const std::string& scene, const std::vector<std::string>& materials,
                              int seeds, bool quick);

// The five rocks' material files: materials/rockN.toml where they exist; otherwise a
// provisional, uncalibrated set scaled 1 : 1.5 : 2 : 3 : 4 like Table 1 is written to
// DIR/materials/provN.toml and *note says so.
std::vector<std::string> rock_materials(const std::string& out_dir, std::string* note,
                                        const std::string& suffix = "");

// Refuses a scene whose `material` is none of the study's rocks (nor a --set material=):
// the study sets each run's rock itself, so a scene of rock5-pb would run as rock5 without
// a word. Throws, naming the scene, its material and --material-suffix.
void check_scene_material(const StudySpec& s);
// Rows case x seed, named "<label>-s<seed>"; every row shares DIR/specimens/seed-N.txt.
SweepTable study_table(const StudySpec& s, const std::string& out_dir);
// Runs the first case of each seed first (they generate the shared specimens), then the rest.
SweepResult run_study(const StudySpec& s, const SweepTable& t, const SweepOptions& o);

struct MeanSd {
  double mean = 0, sd = 0;  // sd: sample standard deviation (0 for one seed)
  int n = 0;                // seeds with a value
};

// The quantities tabulated for every case, by summary key.
struct StudyMetric {
  const char* key;    // flattened summary key
  const char* label;  // column name
};
const std::vector<StudyMetric>& study_metrics();

struct CaseStats {
  StudyCase c;
  std::vector<MeanSd> m;  // per study_metrics()
  // Per study_metrics(), the seeds' values behind m, so that the trends can resample seeds;
  // kPooledCrackProxy's holds each seed's (cracks, cut area) pair.
  std::vector<SeedSample> seeds;
  std::string seed1_dir;  // the first seed's run folder (panels)
  int runs_ok = 0;        // seeds whose run finished and entered the statistics
};
struct StudyStats {
  StudySpec spec;
  std::vector<CaseStats> cases;
  int failed_runs = 0;
};
StudyStats study_stats(const StudySpec& s, const SweepTable& t, const SweepOptions& o);
// The ensemble's ratio of sums, sum(num) / sum(den) over the seeds (e.g. all the cracks of
// a case over all its cut area, as if its cuts were one long cut), where the mean of the
// per-cut ratios is ruled by the cuts with the smallest denominators. sd is the cuts' spread
// about it, sqrt(sum (num - R den)^2 / (N - 1)) / mean(den), so sd / sqrt(N) is its
// standard error to first order; n = 0 when the denominators sum to zero.
MeanSd pooled_ratio(const std::vector<double>& num, const std::vector<double>& den);
const MeanSd& stat(const CaseStats& c, const std::string& key);  // throws on an unknown key
// The seeds' values of a metric; an empty sample where the case holds none (made by hand).
const SeedSample& seed_values(const CaseStats& c, const std::string& key);
size_t metric_index(const std::string& key);  // in study_metrics(); throws
// The metric no summary holds: a case's cracks over its cut area, pooled (pooled_ratio).
inline constexpr const char* kPooledCrackProxy = "specific_energy.pooled_crack_proxy_per_mm2";

}  // namespace rockcut
