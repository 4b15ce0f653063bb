// rockcut: driving a cut: the pick advances, the force history, crack maps, movie
// frames and HDF5 frames are taken at fixed penetrations, checkpoints on a clock.
#include "drivers/cut_run.hpp"

#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <memory>

#include "analysis/cut_stages.hpp"
#include "analysis/fragments.hpp"
#include "drivers/cut_scene.hpp"
#include "drivers/cut_summary.hpp"
#include "drivers/energy_report.hpp"
#include "engine/diagnostics.hpp"
#include "engine/engine.hpp"
#include "io/checkpoint.hpp"
#include "io/progress.hpp"
#include "io/provenance.hpp"
#include "io/read_file.hpp"
#include "io/results_h5.hpp"
#include "io/signals.hpp"

namespace rockcut {

namespace {

constexpr size_t kChipColumns = 7;  // penetration ... crushed discs in chip_history.csv

// The driver's own state, checkpointed beside the Model as JSON.
struct CutState {
  double work = 0;                      // integral of F_c along the travel, step by step [J]
  double peak_fc = 0, peak_fc_pen = 0;  // largest F_c of any step [N], its penetration [m]
  size_t next_map = 0;
  double next_movie = 0, next_hist = 0, next_frag = 0;
  double acc_fc = 0, acc_fn = 0;  // sums since the last history row
  int64_t acc_n = 0;
  double x_entry = 0, tip_x = 0;  // the block's entry face, the pick's start
  double wall_s = 0;              // run time before a resume [s]
  int64_t steps = 0;
  int settle_cracks = 0;  // of the block's settling before the cut
  int settle_loose = 0;
  int settle_thrown = 0;
  double settle_kinetic = 0;  // [J]
  std::vector<std::vector<double>> hist;
  // Per disc, the penetration [mm] of the first fragment check that found it off the rock
  // body (-1: still on it); since bonds never heal, a chip's discs all share one value.
  std::vector<double> left_body_at;
  // One row per fragment check: the fragments (kChipColumns), then the stage sample
  // (stage_row without its penetration).
  std::vector<std::vector<double>> chip_hist;
  std::vector<uint8_t> zone_so_far;  // per disc: in the crushing zone at some check
  EnergyReport energy;               // the budget's reference (output.energy)
  std::vector<std::string> maps;     // the crack maps asked for so far (file names)

  nlohmann::json to_json() const {
    return {{"work", work},
            {"peak_fc", peak_fc},
            {"peak_fc_pen", peak_fc_pen},
            {"next_map", next_map},
            {"next_movie", next_movie},
            {"next_hist", next_hist},
            {"acc_fc", acc_fc},
            {"acc_fn", acc_fn},
            {"acc_n", acc_n},
            {"x_entry", x_entry},
            {"tip_x", tip_x},
            {"wall_s", wall_s},
            {"steps", steps},
            {"settle_cracks", settle_cracks},
            {"settle_loose", settle_loose},
            {"settle_thrown", settle_thrown},
            {"settle_kinetic", settle_kinetic},
            {"hist", hist},
            {"next_frag", next_frag},
            {"left_body_at", left_body_at},
            {"chip_hist", chip_hist},
            {"zone_so_far", zone_so_far},
            {"energy", energy.to_json()},
            {"maps", maps}};
  }
  void from_json(const nlohmann::json& j) {
    work = j.at("work");
    // A checkpoint from before the per-step peak: the peak since the resume.
    peak_fc = j.value("peak_fc", 0.0);
    peak_fc_pen = j.value("peak_fc_pen", 0.0);
    next_map = j.at("next_map");
    next_movie = j.at("next_movie");
    next_hist = j.at("next_hist");
    acc_fc = j.at("acc_fc");
    acc_fn = j.at("acc_fn");
    acc_n = j.at("acc_n");
    x_entry = j.at("x_entry");
    tip_x = j.at("tip_x");
    wall_s = j.at("wall_s");
    steps = j.at("steps");
    settle_cracks = j.at("settle_cracks");
    settle_loose = j.at("settle_loose");
    settle_thrown = j.value("settle_thrown", 0);
    settle_kinetic = j.at("settle_kinetic");
    hist = j.at("hist").get<std::vector<std::vector<double>>>();
    next_frag = j.at("next_frag");
    left_body_at = j.at("left_body_at").get<std::vector<double>>();
    chip_hist = j.at("chip_hist").get<std::vector<std::vector<double>>>();
    zone_so_far = j.value("zone_so_far", std::vector<uint8_t>{});
    if (j.contains("energy")) energy.from_json(j.at("energy"));
    maps = j.value("maps", std::vector<std::string>{});
    // A checkpoint from before the stage samples: those checks have none (NaN).
    const size_t width = kChipColumns + stage_row_names().size() - 1;
    for (auto& row : chip_hist) row.resize(width, std::numeric_limits<double>::quiet_NaN());
  }
  // What the driver indexes by disc, and the rows it writes, have the shapes it gave them.
  void check(size_t discs) const {
    auto bad = [](const std::string& why) { throw std::runtime_error(why); };
    if (!left_body_at.empty() && left_body_at.size() != discs)
      bad("left_body_at holds " + std::to_string(left_body_at.size()) + " entries for " +
          std::to_string(discs) + " discs");
    if (!zone_so_far.empty() && zone_so_far.size() != discs)
      bad("zone_so_far holds " + std::to_string(zone_so_far.size()) + " entries for " +
          std::to_string(discs) + " discs");
    for (const auto& row : hist)
      if (row.size() != hist.front().size()) bad("hist rows differ in length");
    for (double v : {work, acc_fc, acc_fn, next_movie, next_hist, next_frag, x_entry, tip_x})
      if (!std::isfinite(v)) bad("a counter is not a finite number");
  }
};

struct CutRunner {
  const Config& cfg;
  const RunOptions& opt;
  CutSetup s;
  Model m;
  CutState st;
  int pick = 0, fixed = 0;
  std::unique_ptr<ResultsWriter> h5;
  std::vector<uint32_t> initial_bonds;

  CutRunner(const Config& c, const RunOptions& o) : cfg(c), opt(o), s(cut_setup(c)) {}

  double travel() const { return s.speed * m.time; }
  double penetration() const { return cut_penetration(s, travel()); }
  bool done() const {
    return s.stop_travel > 0 ? travel() >= s.stop_travel : penetration() >= s.stop_penetration;
  }

  void start() {
    if (opt.resume) {
      const nlohmann::json js = resume_checkpoint(cfg, opt, m);
      try {
        st.from_json(js);
        st.check(m.p.size());
      } catch (const std::exception& e) {
        throw std::runtime_error(
            opt.out_dir +
            ": --resume: the checkpoint's cut state is damaged: " + json_error_text(e));
      }
      s.x_entry = st.x_entry;
      s.pick.tip_x = st.tip_x;
    } else {
      m = build_cut_model(cfg, s, opt);
      st.x_entry = s.x_entry;
      st.tip_x = s.pick.tip_x;
      st.settle_cracks = s.settle_cracks;
      st.settle_loose = s.settle_loose;
      st.settle_thrown = s.settle_thrown;
      st.settle_kinetic = s.settle_kinetic;
    }
    pick = m.walls.group("pick");
    fixed = m.walls.group("fixed");
    initial_bonds = bonds_per_disc(m.bonds, m.p.size(), false);
    if (cfg.flag("output.results_h5")) h5 = open_results(cfg, opt, m);
  }

  // The same boundary and labels as the summary's (drivers/cut_summary.cpp).
  std::vector<uint8_t> boundary_now() const {
    return discs_touching_walls(m.p, m.walls, {fixed}, 0.05 * s.spec.rmin);
  }
  FragmentResult fragments_of(const std::vector<uint8_t>& boundary) const {
    return find_fragments(m.p, m.bonds, boundary, initial_bonds);
  }

  // Stamps the discs that have newly left the rock body (chip, crushed or loose) and logs
  // the fragments, so that the summary can say when each chip came off.
  void fragment_check(double pen, const FragmentResult& fr, const std::vector<uint8_t>& boundary) {
    if (st.left_body_at.empty()) st.left_body_at.assign(m.p.size(), -1.0);
    for (size_t i = 0; i < fr.id.size(); ++i)
      if (fr.id[i] != kRockBody && st.left_body_at[i] < 0) st.left_body_at[i] = pen * 1e3;
    const Fragment big = fr.fragments.empty() ? Fragment{} : fr.fragments.front();
    std::vector<double> row = {
        pen * 1e3,      double(m.step),  double(fr.fragments.size()), double(big.discs),
        big.area * 1e6, big.feret * 1e3, double(fr.crushed_discs)};
    const StageSample ss = sample_stages(m.p, m.bonds, m.cracks, fr, initial_bonds, boundary,
                                         pick_tip_point(s.pick, travel()), pen, st.zone_so_far);
    const std::vector<double> sr = stage_row(ss);
    row.insert(row.end(), sr.begin() + 1, sr.end());
    st.chip_hist.push_back(row);
  }

  std::string caption(double pen) const {
    size_t tens = 0;
    for (const CrackEvent& c : m.cracks) tens += c.type == CrackType::kTensile;
    char buf[256];
    std::snprintf(buf, sizeof buf, "%s  r = %.1f mm  penetration %.2f mm  tensile %zu  shear %zu",
                  s.mat.name.c_str(), s.pick.corner_radius * 1e3, pen * 1e3, tens,
                  m.cracks.size() - tens);
    return buf;
  }

  void frame(double pen, bool map, bool movie, const FragmentResult& fr) {
    FrameRequest req;
    req.movie = movie;
    req.caption = caption(pen);
    const std::vector<int32_t> ids(fr.id.begin(), fr.id.end());
    req.fragment = ids;
    if (s.window_size > 0) {
      const PickPoint tip = pick_tip_point(s.pick, travel());
      const double w = s.window_size, h = w * cfg.integer("output.image_height_px") /
                                          cfg.integer("output.image_width_px");
      // The top surface just inside the upper edge, the tip a quarter in from the left.
      const double top = std::min(0.1 * h, 0.4 * h + s.pick.cut_depth);
      req.window[0] = tip.x - 0.25 * w;
      req.window[1] = top - h;
      req.window[2] = tip.x + 0.75 * w;
      req.window[3] = top;
    }
    if (map) {
      char name[64];
      std::snprintf(name, sizeof name, "crackmap_%.2fmm.png", pen * 1e3);
      req.file = opt.out_dir + "/" + name;
      st.maps.push_back(name);
      if (h5) h5->append_frame(m, ids);
    }
    if (opt.sink) opt.sink->frame(m, req);
  }

  void history_row(double pen) {
    size_t tens = 0;
    for (const CrackEvent& c : m.cracks) tens += c.type == CrackType::kTensile;
    const double n = st.acc_n > 0 ? double(st.acc_n) : 1.0;
    st.hist.push_back({pen * 1e3, travel() * 1e3, m.time, st.acc_fc / n, st.acc_fn / n,
                       double(tens), double(m.cracks.size() - tens), kinetic_energy(m.p), st.work});
    if (m.params.sim.energy) {
      const std::vector<double> er = st.energy.row(m);
      st.hist.back().insert(st.hist.back().end(), er.begin(), er.end());
    }
    st.acc_fc = st.acc_fn = 0;
    st.acc_n = 0;
  }

  // Takes whatever is due at this penetration.
  void observe(bool movie_on) {
    const double pen = penetration();
    while (pen >= st.next_hist) {
      history_row(pen);
      st.next_hist += s.history_every;
    }
    bool map = false, movie = false;
    while (st.next_map < s.maps_at.size() && pen >= s.maps_at[st.next_map]) {
      map = true;
      ++st.next_map;
    }
    if (movie_on && pen >= st.next_movie) {
      movie = true;
      while (st.next_movie <= pen) st.next_movie += s.movie_every;
    }
    const bool check = s.fragments_every > 0 && pen >= st.next_frag;
    if (!map && !movie && !check) return;
    const std::vector<uint8_t> boundary = boundary_now();
    const FragmentResult fr = fragments_of(boundary);  // one labelling for the frame and the check
    if (map || movie) frame(pen, map, movie, fr);
    if (check) {
      fragment_check(pen, fr, boundary);
      st.next_frag = s.fragments_every * (std::floor(pen / s.fragments_every) + 1);
    }
  }

  // A movie's pictures are drawn by a worker at idle priority, and its ffmpeg, which a team
  // on every core leaves no core: on the 2-core VM the default cut took a median 17.1 s
  // (11.8-20.5) on 2 threads against 14.8 s (14.4-15.1) on 1 (8 runs each,
  // docs/findings/speed.md). So a run that draws one, given no thread count (--threads or
  // OMP_NUM_THREADS), steps on one core fewer than it has.
  void leave_a_core_to_the_movie(bool movie_on) const {
    const int nt = omp_get_max_threads();
    if (!movie_on || opt.threads > 0 || std::getenv("OMP_NUM_THREADS") || nt < 2 ||
        nt < omp_get_num_procs())
      return;
    omp_set_num_threads(nt - 1);
    if (!opt.quiet)
      std::fprintf(stderr,
                   "rockcut: stepping on %d of %d threads, leaving one to the movie's pictures "
                   "(--threads N to choose)\n",
                   nt - 1, nt);
  }

  int loop() {
    const bool movie_on = opt.sink && s.movie_every > 0;
    leave_a_core_to_the_movie(movie_on);
    Engine e(m);
    install_stop_handlers();
    ProgressOptions po;
    if (opt.quiet) po.mode = ProgressMode::kQuiet;
    Progress progress("cut", "mm", po);
    CheckpointClock clock(cfg);
    const auto elapsed = [&] { return clock.elapsed(); };
    if (m.step == 0) observe(movie_on);
    while (!done() && !stop_requested()) {
      // The engine knows nothing of the pick: the cut stamps its cracks with the
      // penetration at the start of the step that broke them.
      const double pen_before = penetration(), t_before = m.time;
      const size_t cracks_before = m.cracks.size();
      try {
        e.step();
      } catch (const Unstable& u) {
        for (size_t k = cracks_before; k < m.cracks.size(); ++k)
          m.cracks[k].penetration = pen_before;
        progress.finish(m.step, pen_before * 1e3, m.cracks.size());
        return stop_unstable(u.what(), elapsed());
      }
      st.energy.after_step(m);
      for (size_t k = cracks_before; k < m.cracks.size(); ++k) m.cracks[k].penetration = pen_before;
      ++st.steps;
      const double fc = -m.walls.group_fx[pick], fn = m.walls.group_fy[pick];
      st.work += fc * s.speed * (m.time - t_before);
      if (fc > st.peak_fc) st.peak_fc = fc, st.peak_fc_pen = penetration();
      st.acc_fc += fc;
      st.acc_fn += fn;
      ++st.acc_n;
      observe(movie_on);
      if (clock.due(m.step)) {
        checkpoint(elapsed());
      }
      progress.update(
          m.step, penetration() * 1e3, m.cracks.size(),
          s.stop_travel > 0 ? travel() / s.stop_travel : penetration() / s.stop_penetration);
    }
    progress.finish(m.step, penetration() * 1e3, m.cracks.size());
    const double wall = elapsed();
    checkpoint(wall);
    return finish(wall, stop_requested(), e.times());
  }

  // Every picture asked for so far is on disk before the checkpoint that counts it done
  // (flush throws if one failed), so a resume never skips a picture.
  void checkpoint(double elapsed) {
    if (opt.sink) opt.sink->flush();
    CutState keep = st;
    keep.wall_s += elapsed;
    save_checkpoint(opt.out_dir, m, keep.to_json(), cfg.to_toml());
  }

  // The force and crack-count plots; returns the sink's list of written images.
  nlohmann::json plots(const std::vector<std::vector<double>>& cols) const {
    PlotRequest pr;
    pr.file = opt.out_dir + "/force.png";
    pr.title = "Cutting force against penetration (" + s.mat.name + ")";
    pr.xlabel = "penetration [mm]";
    pr.ylabel = "force [kN per m of thickness]";
    pr.x = cols[0];
    std::vector<double> fc, fnn;
    for (double v : cols[3]) fc.push_back(v * 1e-3);
    for (double v : cols[4]) fnn.push_back(v * 1e-3);
    pr.series = {{"F_c (cutting)", fc}, {"F_n (normal)", fnn}};
    opt.sink->plot(pr);
    PlotRequest cr = pr;
    cr.file = opt.out_dir + "/cracks.png";
    cr.title = "Microcracks against penetration";
    cr.ylabel = "cracks";
    cr.series = {{"tensile", cols[5]}, {"shear", cols[6]}};
    opt.sink->plot(cr);
    return opt.sink->finish();
  }

  // times: this process's engine (a resumed run's earlier stages are not in them).
  int finish(double wall, bool interrupted, const StageTimes& times) {
    const double total = st.wall_s + wall;
    // A last history row at the final step, so that its work is the summary's.
    if (!interrupted && st.acc_n > 0) history_row(penetration());
    // A last check on the final state, so that every chip in the summary has its time.
    if (s.fragments_every > 0 &&
        (st.chip_hist.empty() || st.chip_hist.back()[0] < penetration() * 1e3)) {
      const std::vector<uint8_t> boundary = boundary_now();
      fragment_check(penetration(), fragments_of(boundary), boundary);
    }
    nlohmann::json j = cut_summary(cfg, s, m, st.to_json(), total);
    j["steps"] = st.steps;
    j["particle_steps_per_s"] = total > 0 ? double(m.p.size()) * double(st.steps) / total : 0.0;
    j["stage_seconds"] = stage_seconds(times);
    j["status"] = interrupted ? "interrupted" : "complete";
    j["interrupted"] = interrupted;
    write_outputs(j);
    if (!opt.quiet)
      std::printf(
          "cut: %zu discs, %lld steps, %.1f s; peak F_c %.3g kN/m; %d tensile, %d shear cracks; "
          "main chip %.1f mm detached, %.1f mm outlined by the cracks (paper: 33 mm)\n",
          m.p.size(), static_cast<long long>(st.steps), total,
          j.value("peak_cutting_force_N", 0.0) * 1e-3, j["cracks"]["tensile"].get<int>(),
          j["cracks"]["shear"].get<int>(), j.value("main_chip_length_mm", 0.0),
          j.value("outlined_chip_length_mm", 0.0));
    if (!opt.quiet && j.contains("stages"))
      std::printf("%s\n", stages_line(j["stages"], penetration()).c_str());
    if (interrupted) {
      std::fprintf(stderr,
                   "rockcut: stopped by signal %d; checkpoint written, resume with --resume\n",
                   stop_signal());
      return 128 + stop_signal();
    }
    return 0;
  }

  // The run went unstable: what it had up to the step before is kept (history, cracks,
  // the results file, pictures), the summary says why it stopped, and no checkpoint of
  // the broken state is written (the last good one stays). Exit code 3.
  int stop_unstable(const std::string& why, double wall) {
    nlohmann::json j = base_summary(cfg, m, st.wall_s + wall, st.steps);
    j["status"] = "unstable";
    j["unstable"] = why;
    j["interrupted"] = false;
    j["stopped_at_penetration_mm"] = penetration() * 1e3;
    j["stopped_at_step"] = m.step;
    write_outputs(j);
    std::fprintf(stderr,
                 "rockcut: the run went unstable and was stopped at penetration %.3f mm (step "
                 "%lld): %s\nrockcut: history, cracks and results up to there are kept; "
                 "summary.json says \"unstable\"\n",
                 penetration() * 1e3, static_cast<long long>(m.step), why.c_str());
    return 3;
  }

  // The tables, the pictures, the results file, cracks.csv, then the summary j: last, so
  // that a summary exists only beside complete outputs.
  void write_outputs(nlohmann::json& j) {
    j["resumed"] = opt.resume;
    if (m.params.sim.energy) j["energy"] = st.energy.summary(m);
    const std::vector<std::vector<double>> cols = write_tables();
    if (opt.sink) j["images"] = images(plots(cols));
    if (h5) {
      h5->write_cracks(m.cracks);
      h5->write_history(history_names(), cols);
      h5->close();
    }
    write_cracks_csv();
    write_json(opt.out_dir, "summary.json", j);
  }

  // The sink's notes, with the crack maps counted on disk: a resumed run drew only those
  // after its checkpoint, the rest were drawn (and flushed) before it.
  nlohmann::json images(nlohmann::json notes) const {
    size_t present = 0;
    nlohmann::json missing = nlohmann::json::array();
    for (const std::string& f : st.maps) {
      std::error_code ec;
      if (std::filesystem::is_regular_file(opt.out_dir + "/" + f, ec))
        ++present;
      else
        missing.push_back(f);
    }
    notes["crack_maps"] = present;
    if (!missing.empty()) notes["crack_maps_missing"] = missing;
    return notes;
  }

  // The history's columns: the cut's, then the energy budget's when it is kept.
  std::vector<std::string> history_names() const {
    std::vector<std::string> names = cut_history_names();
    if (m.params.sim.energy)
      for (const std::string& c : EnergyReport::columns()) names.push_back(c);
    return names;
  }

  // history.csv and chip_history.csv; returns the history as columns.
  std::vector<std::vector<double>> write_tables() const {
    const std::vector<std::string> names = history_names();
    write_csv(opt.out_dir, "history.csv", names, st.hist);
    if (s.fragments_every > 0) {
      std::vector<std::string> cn = {"penetration_mm",
                                     "step",
                                     "fragments",
                                     "largest_fragment_discs",
                                     "largest_fragment_area_mm2",
                                     "largest_fragment_feret_mm",
                                     "crushed_discs"};
      const std::vector<std::string> sn = stage_row_names();
      cn.insert(cn.end(), sn.begin() + 1, sn.end());
      write_csv(opt.out_dir, "chip_history.csv", cn, st.chip_hist);
    }
    std::vector<std::vector<double>> cols(names.size());
    for (const auto& row : st.hist)
      for (size_t c = 0; c < names.size(); ++c) cols[c].push_back(row[c]);
    return cols;
  }

  void write_cracks_csv() const {
    std::vector<std::vector<double>> rows;
    for (const CrackEvent& c : m.cracks)
      rows.push_back({double(c.step), c.time, c.x * 1e3, c.y * 1e3, c.angle, c.length * 1e3,
                      double(int(c.type)), double(m.p.id[c.i]), double(m.p.id[c.j]), c.energy,
                      c.penetration * 1e3});
    write_csv(opt.out_dir, "cracks.csv",
              {"step", "time_s", "x_mm", "y_mm", "angle_rad", "length_mm", "type_0tensile_1shear",
               "disc_a", "disc_b", "energy_J", "penetration_mm"},
              rows);
  }
};

}  // namespace

int run_cut(const Config& cfg, const RunOptions& opt) {
  CutRunner r(cfg, opt);
  r.start();
  return r.loop();
}

void register_cut_scene() {
  register_scene_type({"cut", "a conical pick cutting a bonded rock block (the paper's Fig. 5)",
                       cut_schema(), run_cut});
}

}  // namespace rockcut
