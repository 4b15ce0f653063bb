// rockcut accuracy --out DIR [--quick] [--material NAME] [--scenes DIR] [--seeds N] [--jobs N]
//                  [--group NAME]...
// The error of reference quantities against the wall time they cost (studies/accuracy.*):
// writes DIR/accuracy.csv, DIR/accuracy_seeds.csv, DIR/accuracy.md and, with render/,
// DIR/accuracy.png.
#include <cstdio>
#include <memory>

#include "studies/accuracy.hpp"
#include "tools/commands.hpp"
#ifdef ROCKCUT_HAVE_RENDER
#include "render/report_figures.hpp"
#endif

namespace rockcut::tools {
namespace {

int accuracy(const AccuracyOptions& a) {
  const AccuracyRun run = run_accuracy(a, stdout);
  if (run.stop_signal) {
    std::fprintf(stderr,
                 "rockcut accuracy: stopped by signal %d with %d of %d runs finished. No table "
                 "was written; the same command reuses the finished runs.\n",
                 run.stop_signal, run.runs, run.tasks);
    return 128 + run.stop_signal;
  }
#ifdef ROCKCUT_HAVE_RENDER
  render::draw_accuracy_plot(run.results, a.out + "/accuracy.png");
#endif
  std::printf("accuracy: %zu settings, %d runs in %.0f s; %s/accuracy.md\n", run.results.size(),
              run.runs, run.seconds, a.out.c_str());
  for (const AccuracyResult& r : run.results)
    if (!r.failure.empty()) return 1;
  return 0;
}

const RegisterCommand reg("accuracy", [](CLI::App& app) -> std::function<int()> {
  auto a = std::make_shared<AccuracyOptions>();
  app.description("error of reference quantities against wall time for dt, speeds and disc size");
  app.add_option("--out", a->out, "output folder")->required();
  app.add_flag("--quick", a->quick, "small specimens and fewer cases (< 2 minutes)");
  app.add_option("--material", a->material, "material name or file (default rock5)");
  app.add_option("--scenes", a->scenes, "folder with ucs.toml and cut.toml (default scenes)");
  app.add_option("--seeds", a->seeds,
                 "specimen seeds per UCS and cut setting: means with 95 % intervals (default 1)")
      ->check(CLI::Range(1, 1000));
  app.add_option("--jobs", a->jobs,
                 "runs at once, each a one-thread process (default 1; 2 on a 2-core machine)")
      ->check(CLI::Range(1, 64));
  app.add_option("--group", a->groups,
                 "run only this group, e.g. \"cut dt\" (repeatable; default all)");
  return [a] { return accuracy(*a); };
});

}  // namespace
}  // namespace rockcut::tools
