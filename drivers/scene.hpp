// rockcut: scene types. A scene type declares its keys (a Schema) and a run
// function that builds the model from a Config, drives it and writes its outputs.
#pragma once
#include <chrono>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "engine/engine.hpp"
#include "engine/model.hpp"
#include "io/config.hpp"
#include "io/frame_sink.hpp"
#include "io/results_h5.hpp"
#include "setup/specimen.hpp"

namespace rockcut {

struct RunOptions {
  std::string out_dir;
  std::string scene_path;  // as given on the command line
  int threads = 0;         // 0: OpenMP default
  bool quiet = false;
  bool resume = false;        // continue from out_dir's last checkpoint
  FrameSink* sink = nullptr;  // pictures; nullptr draws nothing
  // Refuse a specimen or box estimated above this many discs (--max-discs): a limit of
  // the machine, not part of the scene (a sweep's finished rows stay finished).
  double max_discs = kDefaultMaxDiscs;
};

struct SceneType {
  std::string name;
  std::string doc;
  Schema schema;
  // Returns the process exit code; writes out_dir/summary.json and friends.
  std::function<int(const Config&, const RunOptions&)> run;
  std::vector<std::string> unused_common;  // common keys it ignores: refused if given
};

// Registers the built-in scene types (explicitly: a static library would drop
// self-registering objects).
void register_builtin_scenes();
// Adds one scene type; the scene modules' register_* functions call it.
void register_scene_type(SceneType t);
const SceneType& scene_type(const std::string& name);
// Takes the output folder's RunLock (a second run into it stops with the holder's pid),
// prepares the folder and runs the scene.
int run_scene(const Config& cfg, const RunOptions& opt);
// Before a run writes into dir (under its lock): removes the temps a killed run left;
// removes an old summary.json (kept on a resume when it says "interrupted"), so that a
// folder whose new run fails never shows an old summary as its result; a fresh run also
// removes old checkpoints, so that --resume cannot pick up another run.
void prepare_output_folder(const std::string& dir, bool resume, bool quiet);

// --resume: loads out_dir's checkpoint into m and returns the driver's state; throws a
// ConfigError when there is none or it holds another scene.
nlohmann::json resume_checkpoint(const Config& cfg, const RunOptions& opt, Model& m);
// The run's results.h5: a new one with m's static data, or on --resume the file the
// interrupted run left (io/results_h5.hpp, ResultsWriter::resume).
std::unique_ptr<ResultsWriter> open_results(const Config& cfg, const RunOptions& opt,
                                            const Model& m);

// When a run checkpoints: every output.checkpoint_every steps and every
// output.checkpoint_every_s seconds of its loop; also the loop's clock.
class CheckpointClock {
 public:
  explicit CheckpointClock(const Config& cfg)
      : every_steps_(cfg.integer("output.checkpoint_every")),
        every_s_(cfg.num("output.checkpoint_every_s")),
        t0_(std::chrono::steady_clock::now()) {}
  double elapsed() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
  }
  // True when a checkpoint is due after `step`; the caller then writes it.
  bool due(int64_t step) {
    if (!((every_steps_ > 0 && step % every_steps_ == 0) ||
          (every_s_ > 0 && elapsed() - last_ >= every_s_)))
      return false;
    last_ = elapsed();
    return true;
  }

 private:
  int64_t every_steps_;
  double every_s_;
  std::chrono::steady_clock::time_point t0_;
  double last_ = 0;
};

// Fills SimParams from the common "sim.*" keys.
void apply_sim_keys(const Config& cfg, SimParams& sim);

// The summary every run writes: resolved scene, seed, provenance, sizes, timing.
nlohmann::json base_summary(const Config& cfg, const Model& m, double wall_s, int64_t steps);
// The engine's seconds in each stage, and the thread-seconds its threads waited for the
// slowest one at the parallel stages (0 on one thread): summary.json's "stage_seconds".
nlohmann::json stage_seconds(const StageTimes& st);
// Writes json to dir/name atomically (creating dir).
void write_json(const std::string& dir, const std::string& name, const nlohmann::json& j);
// Writes a CSV of named columns atomically.
void write_csv(const std::string& dir, const std::string& name,
               const std::vector<std::string>& header,
               const std::vector<std::vector<double>>& rows);

}  // namespace rockcut
