// rockcut sweep TABLE --out DIR [--jobs J] [--threads-per-job T] [--emit slurm|parallel]
//               [--scene FILE] [--set key=value]... [--combine-only]
#include <memory>
#include <thread>

#include "io/signals.hpp"
#include "studies/sweep_run.hpp"
#include "tools/commands.hpp"

namespace rockcut::tools {
namespace {

struct SweepArgs {
  std::string table, scene, emit;
  SweepOptions opt;
  bool combine_only = false, quiet = false;
};

int sweep(SweepArgs& a) {
  const SweepTable t = read_sweep_table(a.table, a.scene);
  a.opt.progress = !a.quiet;
  if (a.opt.jobs <= 0)
    a.opt.jobs =
        std::max(1, static_cast<int>(std::thread::hardware_concurrency()) / a.opt.threads_per_job);
  if (!a.emit.empty()) {
    for (const std::string& f : emit_sweep_scripts(t, a.opt, a.table, a.emit == "slurm"))
      std::printf("wrote %s\n", f.c_str());
    return 0;
  }
  if (a.combine_only) {
    std::printf("wrote %s\n", write_sweep_csv(t, a.opt).c_str());
    return 0;
  }
  const SweepResult r = run_sweep(t, a.opt);
  const std::string csv = write_sweep_csv(t, a.opt);
  std::printf("sweep: %d run, %d skipped, %d failed, %d interrupted in %.1f s; wrote %s\n", r.done,
              r.skipped, r.failed, r.interrupted, r.seconds, csv.c_str());
  for (size_t k = 0; k < r.rows.size(); ++k)
    if (r.rows[k].status == RowStatus::kFailed)
      std::printf("  failed: %s (exit code %d): %s/error.log\n", t.rows[k].name.c_str(),
                  r.rows[k].exit_code, sweep_row_dir(a.opt, t.rows[k]).c_str());
  if (r.stopped) return 128 + (stop_signal() ? stop_signal() : 2);
  return r.failed > 0 ? 1 : 0;
}

const RegisterCommand reg("sweep", [](CLI::App& app) -> std::function<int()> {
  auto a = std::make_shared<SweepArgs>();
  a->opt.jobs = 0;
  app.description(
      "run every row of a table (CSV or TOML) as its own `rockcut run` (docs/user/sweeps.md)");
  app.add_option("table", a->table,
                 "sweep table: .csv (header: scene, name, seed, scene keys) or .toml ([[row]])")
      ->required();
  app.add_option("--out", a->opt.out_dir, "output folder (one sub-folder per row)")->required();
  app.add_option("--scene", a->scene, "scene file for rows without a scene column");
  app.add_option("--jobs,-j", a->opt.jobs, "rows run at once (default: cores / threads-per-job)")
      ->check(CLI::Range(0, 4096));
  app.add_option("--threads-per-job", a->opt.threads_per_job,
                 "OpenMP threads of each run (default 1)")
      ->check(CLI::Range(1, 1024));
  app.add_option("--set", a->opt.extra_sets,
                 "key=value given to every row (after its own columns)");
  app.add_option("--emit", a->emit,
                 "write cluster scripts instead of running: slurm (sweep.slurm + "
                 "jobs.txt + combine.sh) or parallel (jobs.txt + combine.sh)")
      ->check(CLI::IsMember({"slurm", "parallel"}));
  app.add_option("--binary", a->opt.binary, "rockcut executable the rows run (default: this one)");
  app.add_option("--max-discs", a->opt.max_discs,
                 "--max-discs of every row's run (default: the run's, 1000000)")
      ->check(CLI::Range(1.0, 4e9));
  app.add_flag("--combine-only", a->combine_only,
               "only (re)build DIR/sweep.csv from the row folders");
  app.add_flag("--quiet", a->quiet, "no progress line");
  return [a] { return sweep(*a); };
});

}  // namespace
}  // namespace rockcut::tools
