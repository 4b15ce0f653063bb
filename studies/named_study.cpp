// rockcut: a whole named study: materials, sweep, statistics, trends and tables.
#include "studies/named_study.hpp"

#include <chrono>
#include <filesystem>
#include <stdexcept>

#include "io/atomic_file.hpp"

namespace fs = std::filesystem;

namespace rockcut {

std::string default_cut_scene() {
  if (fs::exists("scenes/cut.toml")) return fs::absolute("scenes/cut.toml").string();
  return std::string(ROCKCUT_SOURCE_DIR) + "/scenes/cut.toml";
}

StudyRun run_named_study(const std::string& kind, const std::string& out_dir,
                         const std::string& scene, int seeds, bool quick,
                         const std::vector<std::string>& sets, SweepOptions o,
                         const std::string& material_suffix) {
  const auto t0 = std::chrono::steady_clock::now();
  StudyRun run;
  const std::vector<std::string> mats = rock_materials(out_dir, &run.note, material_suffix);
  StudySpec spec;
  if (kind == "corner-radius")
    spec = corner_radius_study(scene, mats[4], seeds, quick);
  else if (kind == "rock-strength")
    spec = rock_strength_study(scene, mats, seeds, quick);
  else
    throw std::runtime_error("unknown study \"" + kind +
                             "\" (expected corner-radius or rock-strength)");
  spec.sets.insert(spec.sets.end(), sets.begin(), sets.end());
  // A suffix names the rocks outright; provisional ones stand in for missing ones (the
  // note says so): neither is a scene key overridden unasked.
  if (run.note.empty() && material_suffix.empty()) check_scene_material(spec);
  o.out_dir = (fs::path(out_dir) / "runs").string();
  const SweepTable t = study_table(spec, out_dir);
  run.sweep = run_study(spec, t, o);
  if (run.sweep.stopped) {
    // Outputs are complete or absent: a stopped study leaves its finished runs (the same
    // command resumes them) and the rows' status, but no table of a part of the seeds.
    // The figures' names are those tools/cmd_study.cpp's study_figures draws.
    remove_outputs(out_dir, {"table.csv", "table.json", "table.md", "fig10_corner_radius.png",
                             "fig11_rock_strength.png", "specific_energy_bars.png"});
    write_sweep_csv(t, o);
    run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return run;
  }
  run.stats = study_stats(spec, t, o);
  run.trends =
      kind == "corner-radius" ? corner_radius_trends(run.stats) : rock_strength_trends(run.stats);
  write_study_tables(run.stats, run.trends, out_dir);
  write_sweep_csv(t, o);
  run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return run;
}

}  // namespace rockcut
