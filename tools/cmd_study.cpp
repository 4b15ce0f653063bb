// rockcut study corner-radius|rock-strength|long-cut --out DIR [--seeds N] [--jobs J] [--quick]
// [--set k=v]...
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <thread>

#include "io/signals.hpp"
#include "studies/long_cut_study.hpp"
#include "studies/named_study.hpp"
#include "tools/commands.hpp"
#ifdef ROCKCUT_HAVE_RENDER
#include "render/report_figures.hpp"
#endif

namespace rockcut::tools {

// Also used by cmd_reproduce.cpp: the figures of a finished study (none without render/).
std::vector<std::string> study_figures(const StudyRun& run, const std::string& out_dir) {
  std::vector<std::string> files;
#ifdef ROCKCUT_HAVE_RENDER
  const bool radius = run.stats.spec.kind == "corner-radius";
  const std::string panel =
      out_dir + (radius ? "/fig10_corner_radius.png" : "/fig11_rock_strength.png");
  try {
    if (render::draw_study_panel(run.stats, panel, radius ? 2 : 3)) files.push_back(panel);
    if (radius) {
      render::draw_energy_bars(run.stats, out_dir + "/specific_energy_bars.png");
      files.push_back(out_dir + "/specific_energy_bars.png");
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rockcut study: figures not drawn: %s\n", e.what());
  }
#else
  (void)run;
  (void)out_dir;
#endif
  return files;
}

namespace {

struct StudyArgs {
  std::string kind, out, scene, suffix, against;
  int seeds = 5, jobs = 0;
  bool quick = false;
  std::vector<std::string> sets;
};

// What a stopped study finished and what the same command would resume; 128 + the signal.
int stopped_study(const std::string& kind, const SweepResult& r) {
  int not_started = 0;
  for (const RowOutcome& row : r.rows) not_started += row.status == RowStatus::kNotRun;
  const int sig = stop_signal() ? stop_signal() : 2;
  std::fprintf(stderr,
               "rockcut study %s: stopped by signal %d: %d run(s) finished now and %d before, "
               "%d interrupted, %d not started, %d failed. No table was written; the same "
               "command resumes the interrupted runs and skips the finished ones.\n",
               kind.c_str(), sig, r.done, r.skipped, r.interrupted, not_started, r.failed);
  return 128 + sig;
}

int long_cut_study(const StudyArgs& a, const SweepOptions& o) {
  if (a.quick || !a.suffix.empty())
    throw std::runtime_error("the long-cut study takes neither --quick nor --material-suffix");
  const LongCutStudy s = run_long_cut_study(
      a.out, a.scene.empty() ? default_long_cut_scene() : a.scene, a.seeds, a.sets, o, a.against);
  if (s.sweep.stopped) return stopped_study(a.kind, s.sweep);
  std::printf(
      "long-cut study: %d runs, %d skipped, %d failed in %.1f s; wrote %s/long_cut.md, "
      "long_cut.json\n\n%s",
      s.sweep.done, s.sweep.skipped, s.sweep.failed, s.seconds, a.out.c_str(),
      long_cut_markdown(s).c_str());
  return s.sweep.failed > 0 ? 1 : 0;
}

int study(const StudyArgs& a) {
  SweepOptions o;
  o.jobs = a.jobs > 0 ? a.jobs : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  o.threads_per_job = 1;
  if (a.kind == "long-cut") return long_cut_study(a, o);
  if (!a.against.empty()) throw std::runtime_error("--against is the long-cut study's option");
  const StudyRun run =
      run_named_study(a.kind, a.out, a.scene.empty() ? default_cut_scene() : a.scene, a.seeds,
                      a.quick, a.sets, o, a.suffix);
  if (!run.note.empty()) std::printf("note: %s\n", run.note.c_str());
  if (run.sweep.stopped) return stopped_study(a.kind, run.sweep);
  for (const std::string& f : study_figures(run, a.out)) std::printf("wrote %s\n", f.c_str());
  std::printf(
      "%s study: %d runs, %d skipped, %d failed in %.1f s; wrote %s/table.csv, table.json, "
      "table.md\n",
      a.kind.c_str(), run.sweep.done, run.sweep.skipped, run.sweep.failed, run.seconds,
      a.out.c_str());
  std::printf("%s", trends_markdown(run.trends).c_str());
  if (run.sweep.stopped) return 128 + (stop_signal() ? stop_signal() : 2);
  return run.sweep.failed > 0 ? 1 : 0;
}

const RegisterCommand reg("study", [](CLI::App& app) -> std::function<int()> {
  auto a = std::make_shared<StudyArgs>();
  app.description(
      "the paper's corner-radius (Sec. 5) or rock-strength (Sec. 6) study, or the long cut, over "
      "seeds "
      "(docs/user/studies.md)");
  app.add_option("kind", a->kind, "corner-radius, rock-strength or long-cut")
      ->required()
      ->check(CLI::IsMember({"corner-radius", "rock-strength", "long-cut"}));
  app.add_option("--out", a->out, "output folder")->required();
  app.add_option("--seeds", a->seeds, "seeds per case (default 5)")->check(CLI::Range(1, 1000));
  app.add_option("--jobs,-j", a->jobs, "runs at once (default: cores)")->check(CLI::Range(0, 4096));
  app.add_flag("--quick", a->quick,
               "small block, 6 mm cut depth, 1 mm penetration (tests, previews)");
  app.add_option("--material-suffix", a->suffix,
                 "use rock1SUFFIX ... rock5SUFFIX, e.g. -fine for the half-size-disc rocks");
  app.add_option("--scene", a->scene,
                 "cut scene file (default scenes/cut.toml; long-cut: scenes/cut-long.toml)");
  app.add_option(
      "--against", a->against,
      "long-cut: an earlier long-cut study's folder; also the change from it to this one");
  app.add_option("--set", a->sets, "key=value for every run (e.g. block.width_mm=40)");
  return [a] { return study(*a); };
});

}  // namespace
}  // namespace rockcut::tools
