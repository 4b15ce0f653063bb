// rockcut reproduce --out DIR [--quick] [--seeds N] [--long-cut-seeds N] [--jobs J]
// The paper's study end to end (studies/reproduce.*): DIR/report.md and DIR/report.html.
#include <memory>

#include "studies/reproduce.hpp"
#include "tools/commands.hpp"

namespace rockcut::tools {
std::vector<std::string> study_figures(const StudyRun& run, const std::string& out_dir);
namespace {

const RegisterCommand reg("reproduce", [](CLI::App& app) -> std::function<int()> {
  auto a = std::make_shared<ReproduceOptions>();
  app.description("run the paper's study and write DIR/report.md and DIR/report.html");
  app.add_option("--out", a->out, "output folder")->required();
  app.add_flag("--quick", a->quick,
               "small blocks, one seed, short cuts (a smoke run in under 2 minutes)");
  app.add_option("--seeds", a->seeds, "seeds per study case (default 3; 1 with --quick)")
      ->check(CLI::Range(0, 100));
  app.add_option("--long-cut-seeds", a->long_cut_seeds,
                 "seeds of the long cut, scenes/cut-long.toml (default 2; 1 with --quick, "
                 "a short cut; 0 skips it)")
      ->check(CLI::Range(0, 100));
  app.add_option("--jobs,-j", a->jobs, "runs at once (default: cores)")->check(CLI::Range(0, 4096));
  return [a] {
    return reproduce(*a,
                     [](const StudyRun& run, const std::string& dir) { study_figures(run, dir); });
  };
});

}  // namespace
}  // namespace rockcut::tools
