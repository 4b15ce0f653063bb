// rockcut: scene types. A scene type declares its keys (a Schema) and a run
// function that builds the model from a Config, drives it and writes its outputs.
#pragma once
#include <functional>
#include <string>

#include <nlohmann/json.hpp>

#include "core/config.hpp"
#include "core/model.hpp"

namespace rockcut {

// Pictures are render/'s business, not core's: a scene hands what it wants drawn to
// an observer that tools/ supplies (render/scene_sink.* implements it).
struct FrameRequest {
  std::string file;            // output path of the image ("" for a movie frame only)
  bool movie = false;          // also (or only) a movie frame
  std::string caption;
  std::vector<int32_t> fragment;   // per disc, for the fragment colour mode; may be empty
  double window[4] = {0, 0, 0, 0};  // world window x0, y0, x1, y1 [m]; all 0 = whole scene
};
struct PlotRequest {
  std::string file, title, xlabel, ylabel;
  std::vector<double> x;
  std::vector<std::pair<std::string, std::vector<double>>> series;
};
class FrameSink {
 public:
  virtual ~FrameSink() = default;
  // Takes a snapshot of the model at once (the caller continues stepping).
  virtual void frame(const Model& m, const FrameRequest& req) = 0;
  virtual void plot(const PlotRequest& req) = 0;
  // Waits for pending work; returns a note for the summary (e.g. the movie's status).
  virtual nlohmann::json finish() = 0;
};

struct RunOptions {
  std::string out_dir;
  std::string scene_path;   // as given on the command line
  int threads = 0;          // 0: OpenMP default
  bool quiet = false;
  bool resume = false;      // continue from out_dir's last checkpoint
  FrameSink* sink = nullptr;  // pictures; nullptr draws nothing
};

struct SceneType {
  std::string name;
  std::string doc;
  Schema schema;
  // Returns the process exit code; writes out_dir/summary.json and friends.
  std::function<int(const Config&, const RunOptions&)> run;
};

// Registers the built-in scene types (explicitly: a static library would drop
// self-registering objects).
void register_builtin_scenes();
const SceneType& scene_type(const std::string& name);
int run_scene(const Config& cfg, const RunOptions& opt);

// Fills SimParams from the common "sim.*" keys.
void apply_sim_keys(const Config& cfg, SimParams& sim);

// The summary every run writes: resolved scene, seed, provenance, sizes, timing.
nlohmann::json base_summary(const Config& cfg, const Model& m, double wall_s, int64_t steps);
// Writes json to dir/name atomically (creating dir).
void write_json(const std::string& dir, const std::string& name, const nlohmann::json& j);
// Writes a CSV of named columns atomically.
void write_csv(const std::string& dir, const std::string& name,
               const std::vector<std::string>& header,
               const std::vector<std::vector<double>>& rows);

struct Specimen;
struct SpecimenSpec;
// The scene's specimen: loaded from the file named by cache_key if it exists (and
// was made with the same seed and recipe), else generated and saved there; always
// saved as out_dir/specimen.txt.
Specimen scene_specimen(const Config& cfg, const std::string& cache_key, const SpecimenSpec& spec,
                        const std::string& out_dir);

// Registration functions of the scene modules.
void register_box_scene();
void register_cut_scene();
void register_lab_scenes();

}  // namespace rockcut
