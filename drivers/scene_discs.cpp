// rockcut: running a "discs" scene: the steps, the trajectories of chosen discs, the
// force on every wall group, the history, states in results.h5, checkpoints and resume.
#include "drivers/scene_discs.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>

#include "drivers/discs_model.hpp"
#include "drivers/energy_report.hpp"
#include "drivers/scene.hpp"
#include "engine/engine.hpp"
#include "io/checkpoint.hpp"
#include "io/progress.hpp"
#include "io/provenance.hpp"
#include "io/results_h5.hpp"
#include "io/signals.hpp"

namespace rockcut {
namespace {

std::vector<std::string> history_names(bool energy) {
  std::vector<std::string> n = {
      "step",     "time_s",   "dt_s",    "kinetic_J", "kinetic_translation_J", "kinetic_rotation_J",
      "strain_J", "contacts", "tensile", "shear"};
  if (energy)
    for (const std::string& c : EnergyReport::columns()) n.push_back(c);
  return n;
}

std::vector<std::string> trajectory_names() {
  return {"step",   "time_s",     "id",        "x_m",  "y_m",  "vx_m_s",
          "vy_m_s", "spin_rad_s", "theta_rad", "fx_N", "fy_N", "torque_Nm"};
}

// The driver's own state, checkpointed beside the Model.
struct DiscsState {
  double wall_s = 0;  // run time before a resume [s]
  std::vector<std::vector<double>> hist, traj, walls;
  std::vector<int64_t> state_steps;  // steps of the states in results.h5
  EnergyReport energy;

  nlohmann::json to_json() const {
    return {{"wall_s", wall_s},
            {"hist", hist},
            {"traj", traj},
            {"walls", walls},
            {"state_steps", state_steps},
            {"energy", energy.to_json()}};
  }
  void from_json(const nlohmann::json& j) {
    wall_s = j.at("wall_s");
    hist = j.at("hist").get<std::vector<std::vector<double>>>();
    traj = j.at("traj").get<std::vector<std::vector<double>>>();
    walls = j.at("walls").get<std::vector<std::vector<double>>>();
    state_steps = j.at("state_steps").get<std::vector<int64_t>>();
    energy.from_json(j.at("energy"));
  }
};

struct DiscsRunner {
  const Config& cfg;
  const RunOptions& opt;
  RunLength len;
  Model m;
  DiscsState st;
  std::unique_ptr<ResultsWriter> h5;
  std::vector<uint32_t> traj_ids;
  std::vector<size_t> traj_index;
  int64_t hist_every = 0, traj_every = 0, walls_every = 0, state_every = 0;
  std::vector<int64_t> state_at;
  std::vector<double> wall_stop;  // per wall: when it stops [s]; 0 for never

  DiscsRunner(const Config& c, const RunOptions& o) : cfg(c), opt(o), len(discs_run_length(c)) {
    hist_every = cfg.integer("output.history_every");
    traj_every = cfg.integer("output.trajectory_every");
    walls_every =
        cfg.integer("output.walls_every") > 0 ? cfg.integer("output.walls_every") : hist_every;
    state_every = cfg.integer("output.state_every");
    for (double s : cfg.list("output.state_at_steps")) {
      if (s != std::floor(s)) cfg.fail("output.state_at_steps", "steps are integers");
      state_at.push_back(int64_t(s));
    }
    std::sort(state_at.begin(), state_at.end());
    wall_stop = discs_wall_stop_times(cfg);
  }

  // Walls whose motion has ended stand still from this step on.
  void stop_walls() {
    for (size_t w = 0; w < wall_stop.size() && w < m.walls.walls.size(); ++w)
      if (wall_stop[w] > 0 && m.time >= wall_stop[w]) {
        Wall& wl = m.walls.walls[w];
        wl.vx = wl.vy = wl.omega = 0;
      }
  }

  bool done() const { return len.steps > 0 ? m.step >= len.steps : m.time >= len.time; }

  void start() {
    if (opt.resume)
      st.from_json(resume_checkpoint(cfg, opt, m));
    else
      m = build_discs_model(cfg);
    if (cfg.flag("output.results_h5")) h5 = open_results(cfg, opt, m);
  }

  // Indices of the traced discs (by id; indices may change when the engine is made).
  void find_traced() {
    traj_ids.clear();
    traj_index.clear();
    for (double v : cfg.list("output.trajectory_ids")) {
      if (v != std::floor(v)) cfg.fail("output.trajectory_ids", "disc ids are integers");
      const auto it = std::find(m.p.id.begin(), m.p.id.end(), uint32_t(v));
      if (it == m.p.id.end())
        cfg.fail("output.trajectory_ids", "no disc of id " + std::to_string(uint32_t(v)));
      traj_ids.push_back(uint32_t(v));
      traj_index.push_back(size_t(it - m.p.id.begin()));
    }
  }

  std::vector<double> history_row() const {
    size_t tens = 0, active = 0;
    for (const CrackEvent& c : m.cracks) tens += c.type == CrackType::kTensile;
    for (size_t k = 0; k < m.contacts.size(); ++k) active += m.contacts.active(k);
    const StoredEnergy e = stored_energy(m);
    std::vector<double> row = {double(m.step),
                               m.time,
                               m.dt,
                               e.kinetic_translation + e.kinetic_rotation,
                               e.kinetic_translation,
                               e.kinetic_rotation,
                               e.strain_contacts + e.strain_bonds + e.strain_walls,
                               double(active),
                               double(tens),
                               double(m.cracks.size() - tens)};
    if (m.params.sim.energy) {
      const std::vector<double> er = st.energy.row(m);
      row.insert(row.end(), er.begin(), er.end());
    }
    return row;
  }

  void trajectory_rows() {
    const ParticleState& p = m.p;
    for (size_t q = 0; q < traj_index.size(); ++q) {
      const size_t k = traj_index[q];
      st.traj.push_back({double(m.step), m.time, double(traj_ids[q]), p.x[k], p.y[k], p.vx[k],
                         p.vy[k], p.w[k], p.theta[k], p.fx[k], p.fy[k], p.t[k]});
    }
  }

  void walls_row() {
    std::vector<double> row = {double(m.step), m.time};
    for (size_t g = 0; g < m.walls.group_names.size(); ++g)
      for (double v : {m.walls.group_fx[g], m.walls.group_fy[g], m.walls.group_m[g]})
        row.push_back(v);
    st.walls.push_back(row);
  }

  bool state_due() const {
    return (state_every > 0 && m.step % state_every == 0) ||
           std::binary_search(state_at.begin(), state_at.end(), m.step);
  }

  void state() {
    if (!h5 || (!st.state_steps.empty() && st.state_steps.back() == m.step)) return;
    h5->append_frame(m, {});
    st.state_steps.push_back(m.step);
  }

  // Takes whatever is due at this step; `last` takes every output once more at the end.
  void observe(bool last) {
    auto due = [&](int64_t every, const std::vector<std::vector<double>>& rows) {
      if (!rows.empty() && int64_t(rows.back()[0]) == m.step) return false;
      return last || m.step % every == 0;
    };
    if (due(hist_every, st.hist)) st.hist.push_back(history_row());
    if (!traj_index.empty() && due(traj_every, st.traj)) trajectory_rows();
    if (!m.walls.empty() && due(walls_every, st.walls)) walls_row();
    if (m.step == 0 || last || state_due()) state();
  }

  int loop();
  int finish(double wall, bool interrupted);
  void checkpoint(double elapsed) {
    DiscsState keep = st;
    keep.wall_s += elapsed;
    save_checkpoint(opt.out_dir, m, keep.to_json(), cfg.to_toml());
  }
};

int DiscsRunner::loop() {
  Engine e(m);
  find_traced();
  install_stop_handlers();
  ProgressOptions po;
  if (opt.quiet) po.mode = ProgressMode::kQuiet;
  Progress progress("discs", "s", po);
  CheckpointClock clock(cfg);
  const auto elapsed = [&] { return clock.elapsed(); };
  if (m.step == 0) observe(false);
  while (!done() && !stop_requested()) {
    e.step();
    st.energy.after_step(m);
    stop_walls();
    observe(false);
    if (clock.due(m.step)) {
      checkpoint(elapsed());
    }
    progress.update(m.step, m.time, m.cracks.size(),
                    len.steps > 0 ? double(m.step) / double(len.steps) : m.time / len.time);
  }
  progress.finish(m.step, m.time, m.cracks.size());
  const bool interrupted = stop_requested();
  if (!interrupted) observe(true);
  const double wall = elapsed();
  checkpoint(wall);
  return finish(st.wall_s + wall, interrupted);
}

int DiscsRunner::finish(double wall, bool interrupted) {
  nlohmann::json j = base_summary(cfg, m, wall, m.step);
  j["interrupted"] = interrupted;
  j["resumed"] = opt.resume;
  const StoredEnergy se = stored_energy(m);
  j["kinetic_energy_J"] = se.kinetic_translation + se.kinetic_rotation;
  j["strain_energy_J"] = se.strain_contacts + se.strain_bonds + se.strain_walls;
  if (m.params.sim.energy) j["energy"] = st.energy.summary(m);
  j["state_hash"] = model_hash(m);
  j["run"] = {{"steps", len.steps}, {"time_s", len.time}};
  nlohmann::json groups = nlohmann::json::object();
  for (size_t g = 0; g < m.walls.group_names.size(); ++g)
    groups[m.walls.group_names[g]] = {{"fx_N", m.walls.group_fx[g]},
                                      {"fy_N", m.walls.group_fy[g]},
                                      {"moment_Nm", m.walls.group_m[g]}};
  j["wall_groups_at_end"] = groups;
  j["trajectory_ids"] = traj_ids;
  j["states_in_results_h5"] = st.state_steps;
  j["velocities"] = "at the half step before the positions (centred differences)";
  const std::vector<std::string> hn = history_names(m.params.sim.energy);
  write_csv(opt.out_dir, "history.csv", hn, st.hist);
  if (!traj_index.empty()) write_csv(opt.out_dir, "trajectory.csv", trajectory_names(), st.traj);
  if (!m.walls.empty()) {
    std::vector<std::string> wn = {"step", "time_s"};
    for (const std::string& g : m.walls.group_names)
      for (const char* c : {"_fx_N", "_fy_N", "_moment_Nm"}) wn.push_back(g + c);
    write_csv(opt.out_dir, "walls.csv", wn, st.walls);
  }
  if (h5) {
    std::vector<std::vector<double>> cols(hn.size());
    for (const auto& row : st.hist)
      for (size_t c = 0; c < hn.size(); ++c) cols[c].push_back(row[c]);
    h5->write_cracks(m.cracks);
    h5->write_history(hn, cols);
    h5->close();
  }
  write_json(opt.out_dir, "summary.json", j);
  if (!opt.quiet)
    std::printf("discs: %zu discs, %zu walls, %lld steps, t = %.6g s, %zu cracks (%.2f s)\n",
                m.p.size(), m.walls.walls.size(), static_cast<long long>(m.step), m.time,
                m.cracks.size(), wall);
  if (interrupted) {
    std::fprintf(stderr,
                 "rockcut: stopped by signal %d; checkpoint written, resume with --resume\n",
                 stop_signal());
    return 128 + stop_signal();
  }
  return 0;
}

int run_discs(const Config& cfg, const RunOptions& opt) {
  DiscsRunner r(cfg, opt);
  r.start();
  return r.loop();
}

}  // namespace

void register_discs_scene() {
  register_scene_type({"discs",
                       "any discs (listed, from a file, on a lattice or packed), walls, bonds "
                       "and gravity (docs/user/discs-scene.md)",
                       discs_schema(), run_discs});
}

}  // namespace rockcut
