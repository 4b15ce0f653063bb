// rockcut: scene registry, the keys every scene shares, and run outputs.
#include "drivers/scene.hpp"

#include <omp.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "drivers/cut_run.hpp"
#include "drivers/scene_box.hpp"
#include "drivers/scene_discs.hpp"
#include "drivers/scene_lab.hpp"
#include "io/atomic_file.hpp"
#include "io/checkpoint.hpp"
#include "io/provenance.hpp"
#include "io/run_lock.hpp"

namespace rockcut {
namespace {

std::map<std::string, SceneType>& scenes() {
  static std::map<std::string, SceneType> s;
  return s;
}

Schema scene_common_schema() {
  return {
      {"scene", KeyType::kString, "box", "", "scene type (see the sections below)"},
      {"title", KeyType::kString, "", "", "free text shown in captions and summaries"},
      {"seed", KeyType::kInt, "1", "", "seed of the specimen and the bond strengths", 0,
       4294967295.0},
      {"sim.thickness_m", KeyType::kFloat, "1.0", "m",
       "disc thickness t (PFC2D: 1 m; forces per metre)", 1e-6, 100},
      {"sim.damping",
       KeyType::kString,
       "local",
       "",
       "local (PFC), viscous (contact dashpots) or none",
       -1e308,
       1e308,
       {"local", "viscous", "none"}},
      {"sim.local_damping", KeyType::kFloat, "0.7", "", "local damping coefficient alpha", 0, 0.99},
      {"sim.viscous_beta", KeyType::kFloat, "0.0", "", "viscous damping, fraction of critical", 0,
       1},
      {"sim.gravity_m_s2", KeyType::kFloatList, "[0, 0]", "m/s^2", "gravity (gx, gy)", -1e4, 1e4},
      {"sim.dt_safety", KeyType::kFloat, "0.8", "", "fraction of the critical timestep estimate",
       0.01, 1.0},
      {"sim.dt_s", KeyType::kFloat, "0", "s",
       "fixed timestep; 0 for automatic (a step above the estimate warns)", 0, 1},
      {"sim.dt_every", KeyType::kInt, "50", "steps", "steps between timestep re-estimates", 1, 1e6},
      {"sim.skin_fraction", KeyType::kFloat, "0.2", "",
       "neighbour skin, fraction of the largest radius", 0.01, 5},
      {"sim.guard_every", KeyType::kInt, "100", "steps", "steps between stability checks", 1, 1e9},
      {"sim.guard_overlap", KeyType::kFloat, "0.5", "",
       "largest overlap allowed, fraction of the smaller radius", 0.01, 2},
      {"output.energy", KeyType::kBool, "false", "",
       "keep the energy budget (boundary and body work, kinetic and strain energy, slip, "
       "damping, bond breaks, the balance error): history.csv columns and summary.json's energy "
       "(docs/user/energy.md)"},
      {"output.history_every", KeyType::kInt, "100", "steps",
       "steps between history rows (lab scenes: between curve rows)", 1, 1e9},
      {"output.checkpoint_every", KeyType::kInt, "0", "steps",
       "steps between checkpoints; 0 for none but the last", 0, 1e12},
      {"output.checkpoint_every_s", KeyType::kFloat, "60", "s",
       "wall-clock seconds between checkpoints; 0 for none", 0, 1e9},
  };
}

}  // namespace

void apply_sim_keys(const Config& cfg, SimParams& sim) {
  sim.thickness = cfg.num("sim.thickness_m");
  const std::string& d = cfg.str("sim.damping");
  sim.damping = d == "local"     ? DampingKind::kLocal
                : d == "viscous" ? DampingKind::kViscous
                                 : DampingKind::kNone;
  sim.local_damping = cfg.num("sim.local_damping");
  sim.viscous_beta = cfg.num("sim.viscous_beta");
  const auto& g = cfg.list("sim.gravity_m_s2");
  if (g.size() != 2) cfg.fail("sim.gravity_m_s2", "expected two numbers (gx, gy)");
  sim.gx = g[0];
  sim.gy = g[1];
  sim.dt_safety = cfg.num("sim.dt_safety");
  sim.dt_user = cfg.num("sim.dt_s");
  sim.dt_every = static_cast<int>(cfg.integer("sim.dt_every"));
  sim.skin_fraction = cfg.num("sim.skin_fraction");
  sim.guard_every = static_cast<int>(cfg.integer("sim.guard_every"));
  sim.guard_overlap = cfg.num("sim.guard_overlap");
  sim.energy = cfg.values.count("output.energy") && cfg.flag("output.energy");
}

nlohmann::json resume_checkpoint(const Config& cfg, const RunOptions& opt, Model& m) {
  nlohmann::json js;
  std::string toml, note;
  if (!load_checkpoint(opt.out_dir, m, js, toml, &note))
    throw ConfigError(opt.out_dir + ": --resume: no checkpoint in this folder");
  if (!note.empty()) std::fprintf(stderr, "rockcut: %s\n", note.c_str());
  if (toml != cfg.to_toml())
    throw ConfigError(opt.out_dir + ": --resume: the scene differs from the checkpoint's");
  return js;
}

std::unique_ptr<ResultsWriter> open_results(const Config& cfg, const RunOptions& opt,
                                            const Model& m) {
  const std::string path = opt.out_dir + "/results.h5";
  if (opt.resume) {
    // Keeps the frames and cracks written before the checkpoint.
    std::string note;
    auto h5 =
        ResultsWriter::resume(path, provenance(), cfg.to_toml(), cfg.integer("seed"), m, &note);
    if (!note.empty()) std::fprintf(stderr, "rockcut: %s\n", note.c_str());
    return h5;
  }
  auto h5 = std::make_unique<ResultsWriter>(path, provenance(), cfg.to_toml(), cfg.integer("seed"));
  h5->write_static(m);
  return h5;
}

void register_scene_type(SceneType t) {
  register_schema(t.name, t.schema, t.unused_common);
  scenes()[t.name] = std::move(t);
}

void register_builtin_scenes() {
  if (!scenes().empty()) return;
  register_common_schema(scene_common_schema());
  register_box_scene();
  register_cut_scene();
  register_discs_scene();
  register_lab_scenes();
}

const SceneType& scene_type(const std::string& name) {
  auto it = scenes().find(name);
  if (it == scenes().end()) throw ConfigError("unknown scene type '" + name + "'");
  return it->second;
}

void prepare_output_folder(const std::string& dir, bool resume, bool quiet) {
  namespace fs = std::filesystem;
  const std::vector<std::string> temps = remove_stale_temps(dir);
  if (!temps.empty() && !quiet)
    std::fprintf(stderr, "rockcut: removed %zu unfinished temp file(s) of an earlier run in '%s'\n",
                 temps.size(), dir.c_str());
  const std::string summary = dir + "/summary.json";
  std::error_code ec;
  if (fs::exists(summary, ec)) {
    // A resume keeps an interrupted run's summary (still true until the resume ends);
    // any other summary describes outputs this run is about to replace.
    bool interrupted = false;
    try {
      interrupted =
          resume && nlohmann::json::parse(std::ifstream(summary)).value("interrupted", false);
    } catch (const std::exception&) {
    }
    if (!interrupted && !fs::remove(summary, ec) && ec)
      throw OutputError("cannot remove the old '" + summary + "': " + ec.message());
  }
  if (resume) return;
  // A fresh run: an old checkpoint must not be resumed beside this run's files.
  for (const char* f : {kCheckpointFile, kCheckpointPrev}) fs::remove(dir + "/" + f, ec);
}

int run_scene(const Config& cfg, const RunOptions& opt) {
  if (opt.threads > 0) omp_set_num_threads(opt.threads);
  std::error_code ec;
  if (std::filesystem::exists(opt.out_dir, ec) && !std::filesystem::is_directory(opt.out_dir, ec))
    throw ConfigError("--out '" + opt.out_dir + "': exists and is not a folder");
  const RunLock lock(opt.out_dir);  // creates the folder; refuses one in use
  prepare_output_folder(opt.out_dir, opt.resume, opt.quiet);
  return scene_type(cfg.scene).run(cfg, opt);
}

nlohmann::json base_summary(const Config& cfg, const Model& m, double wall_s, int64_t steps) {
  nlohmann::json j;
  j["status"] = "complete";  // the cut says "interrupted" or "unstable" where it stopped early
  j["provenance"] = provenance();
  j["scene"] = cfg.to_json();
  j["scene_file"] = cfg.file;
  j["seed"] = cfg.integer("seed");
  j["discs"] = m.p.size();
  j["bonds"] = {{"total", m.bonds.size()}, {"intact", m.bonds.intact_count()}};
  j["walls"] = m.walls.walls.size();
  j["steps"] = steps;
  j["time_s"] = m.time;
  j["timestep_s"] = m.dt;
  j["wall_time_s"] = wall_s;
  j["threads"] = omp_get_max_threads();
  j["particle_steps_per_s"] = wall_s > 0 ? double(m.p.size()) * double(steps) / wall_s : 0.0;
  size_t tensile = 0, shear = 0;
  for (const CrackEvent& c : m.cracks) (c.type == CrackType::kTensile ? tensile : shear)++;
  j["cracks"] = {{"tensile", tensile}, {"shear", shear}, {"total", tensile + shear}};
  return j;
}

nlohmann::json stage_seconds(const StageTimes& st) {
  return {{"neighbour", st.neighbour}, {"contacts_and_bonds", st.contacts},
          {"bond_breaks", st.breaks},  {"walls", st.walls},
          {"integrate", st.integrate}, {"guard", st.guard},
          {"thread_waits", st.waits}};
}

void write_json(const std::string& dir, const std::string& name, const nlohmann::json& j) {
  std::filesystem::create_directories(dir);
  write_file_atomic(dir + "/" + name, j.dump(2) + "\n");
}

void write_csv(const std::string& dir, const std::string& name,
               const std::vector<std::string>& header,
               const std::vector<std::vector<double>>& rows) {
  std::ostringstream o;
  o.precision(10);
  for (size_t k = 0; k < header.size(); ++k) o << (k ? "," : "") << header[k];
  o << "\n";
  for (const auto& r : rows) {
    for (size_t k = 0; k < r.size(); ++k) o << (k ? "," : "") << r[k];
    o << "\n";
  }
  std::filesystem::create_directories(dir);
  write_file_atomic(dir + "/" + name, o.str());
}

}  // namespace rockcut
