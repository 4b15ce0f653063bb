// rockcut export-lammps SCENE --out DIR [--set key=value]... [--steps N] [--thermo-every N]
//                        [--dt S]
// Writes the initial state of a discs (or box) scene as DIR/data.lmp and DIR/in.lmp for
// LAMMPS (docs/user/lammps.md), and DIR/export.json: the timestep both codes must use, the
// commands that run each, and what differs between the two models.
#include <cstdio>
#include <filesystem>
#include <memory>

#include "drivers/discs_model.hpp"
#include "drivers/scene.hpp"
#include "drivers/scene_box.hpp"
#include "engine/engine.hpp"
#include "io/atomic_file.hpp"
#include "io/config.hpp"
#include "io/lammps_export.hpp"
#include "tools/commands.hpp"

namespace rockcut::tools {
namespace {

struct ExportArgs {
  std::string scene, out;
  std::vector<std::string> sets;
  int64_t steps = 1000, thermo_every = 1;
  double dt = 0;
};

int export_lammps(const ExportArgs& a) {
  const Config cfg = load_config(a.scene, a.sets);
  Model m;
  if (cfg.scene == "discs")
    m = build_discs_model(cfg);
  else if (cfg.scene == "box")
    m = build_box_model(cfg);
  else
    throw ConfigError(a.scene + ": export-lammps takes \"discs\" and \"box\" scenes, not \"" +
                      cfg.scene + "\"");
  // The step both codes take: given, the scene's fixed one, or rockcut's first estimate.
  double dt = a.dt > 0 ? a.dt : m.params.sim.dt_user;
  if (!(dt > 0)) {
    Model probe = m;
    const Engine e(probe);
    dt = probe.dt;
  }
  // rockcut's velocities are those of half a step before its positions; LAMMPS' of the
  // same instant. One step of rockcut at dt gives the half step after, and their mean the
  // velocity at step 0, so that both codes follow the same trajectory.
  {
    Model probe = m;
    probe.params.sim.dt_user = dt;
    Engine e(probe);
    e.step();
    for (size_t k = 0; k < m.p.size(); ++k) {
      m.p.vx[k] = 0.5 * (m.p.vx[k] + probe.p.vx[k]);
      m.p.vy[k] = 0.5 * (m.p.vy[k] + probe.p.vy[k]);
      m.p.w[k] = 0.5 * (m.p.w[k] + probe.p.w[k]);
    }
  }
  if (m.skin <= 0) {
    double rmax = 0;
    for (double r : m.p.r) rmax = std::max(rmax, r);
    m.skin = m.params.sim.skin_fraction * rmax;
  }
  LammpsExportOptions o;
  o.dt = dt;
  o.steps = a.steps;
  o.thermo_every = a.thermo_every;
  const LammpsExport ex = lammps_export(m, o);
  std::filesystem::create_directories(a.out);
  write_file_atomic(a.out + "/data.lmp", ex.data);
  write_file_atomic(a.out + "/in.lmp", ex.input);
  char dts[40];
  std::snprintf(dts, sizeof dts, "%.17g", dt);
  std::string same = "rockcut run " + a.scene + " --out OUT --set sim.dt_s=" + dts;
  for (const std::string& s : a.sets) same += " --set '" + s + "'";
  nlohmann::json j = {{"scene", a.scene},
                      {"scene_type", cfg.scene},
                      {"discs", m.p.size()},
                      {"bonds", m.bonds.size()},
                      {"walls", m.walls.walls.size()},
                      {"timestep_s", dt},
                      {"steps", a.steps},
                      {"atom_ids", "rockcut id + 1"},
                      {"lammps", "cd " + a.out + " && lmp -in in.lmp -log log.lammps"},
                      {"rockcut", same},
                      {"differences", ex.notes}};
  write_file_atomic(a.out + "/export.json", j.dump(2) + "\n");
  std::printf("export-lammps: %zu discs, %zu bonds, %zu walls, dt %s s, %lld steps -> %s\n",
              m.p.size(), m.bonds.size(), m.walls.walls.size(), dts,
              static_cast<long long>(a.steps), a.out.c_str());
  return 0;
}

const RegisterCommand reg("export-lammps", [](CLI::App& app) -> std::function<int()> {
  auto a = std::make_shared<ExportArgs>();
  app.description("write a scene's initial state as a LAMMPS data file and input script");
  app.add_option("scene", a->scene, "scene file (TOML): a discs or box scene")->required();
  app.add_option("--out", a->out, "output folder")->required();
  app.add_option("--set", a->sets, "override a scene key: key=value (repeatable)");
  app.add_option("--steps", a->steps, "run length of the LAMMPS input")
      ->check(CLI::Range(0, 1 << 30));
  app.add_option("--thermo-every", a->thermo_every, "steps between thermo rows")
      ->check(CLI::Range(1, 1 << 30));
  app.add_option("--dt", a->dt, "timestep [s]; default: sim.dt_s, else rockcut's first estimate")
      ->check(CLI::PositiveNumber);
  return [a] { return export_lammps(*a); };
});

}  // namespace
}  // namespace rockcut::tools
