// rockcut: accuracy against run time (see accuracy.hpp).
#include "studies/accuracy.hpp"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "engine/engine.hpp"
#include "engine/model.hpp"
#include "io/atomic_file.hpp"
#include "io/child_process.hpp"
#include "io/read_file.hpp"
#include "io/signals.hpp"
#include "studies/report_study.hpp"

namespace fs = std::filesystem;

namespace rockcut {

namespace {

std::string fmt(double v, int prec = 4) { return format_g(v, prec); }

// Contact time of a head-on collision of two equal discs, no damping, against the
// linear spring's half period pi sqrt(m_eff / K_n), K_n the particles in series.
AccuracyResult run_collision(const AccuracyCase& c, double safety) {
  AccuracyResult r;
  r.c = c;
  const auto t0 = std::chrono::steady_clock::now();
  Model m;
  Material mat;
  mat.kn = 1e9;
  mat.ks = 4e8;
  mat.mu = 0.5;
  m.params.materials = {mat};
  m.params.sim.damping = DampingKind::kNone;
  m.params.sim.dt_safety = safety;
  const double R = 1e-3, v = 0.1, gap0 = 0.02 * R;
  m.p.add(0.0, 0.0, R, mat.density, m.params.sim.thickness, 0);
  m.p.add(2 * R + gap0, 0.0, R, mat.density, m.params.sim.thickness, 0);
  m.p.vx[0] = v;
  m.p.vx[1] = -v;
  const double meff = 0.5 * m.p.m[0], Kn = 0.5 * mat.kn;
  const double analytic = M_PI * std::sqrt(meff / Kn);
  Engine e(m);
  auto overlap = [&] { return 2 * R - std::hypot(m.p.x[1] - m.p.x[0], m.p.y[1] - m.p.y[0]); };
  // Contact start and end by linear interpolation of the overlap between steps.
  double prev = overlap(), t_in = -1, t_out = -1;
  for (int k = 0; k < 1000000 && t_out < 0; ++k) {
    const double t_prev = m.time;
    e.step();
    const double now = overlap();
    if (t_in < 0 && prev <= 0 && now > 0)
      t_in = t_prev + (m.time - t_prev) * (-prev) / (now - prev);
    if (t_in >= 0 && prev > 0 && now <= 0) t_out = t_prev + (m.time - t_prev) * prev / (prev - now);
    prev = now;
  }
  r.wall_s = r.process_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (t_out < 0) {
    r.failure = "discs did not separate";
    return r;
  }
  r.q["contact_time_s"] = t_out - t_in;
  r.q["steps_in_contact"] = (t_out - t_in) / m.dt;
  r.err["contact_time_s"] = std::abs(t_out - t_in - analytic) / analytic;
  return r;
}

double json_num(const nlohmann::json& j, const std::string& key, const std::string& file) {
  if (!j.contains(key) || !j[key].is_number())
    throw std::runtime_error("accuracy: " + file + " has no number '" + key + "'");
  return j[key].get<double>();
}

AccuracyResult run_scene_case(const AccuracyCase& c, const AccuracyOptions& a,
                              const std::string& dir) {
  AccuracyResult r;
  r.c = c;
  fs::create_directories(dir);
  const std::string scene = a.scenes + "/" + c.scene + ".toml";
  std::vector<std::string> argv = {self_executable(), "run",       scene, "--out", dir,
                                   "--quiet",         "--threads", "1"};
  for (const auto& s : c.sets) argv.insert(argv.end(), {"--set", s});
  const std::string log = dir + "/child.log";
  const auto t0 = std::chrono::steady_clock::now();
  const ChildExit e = run_child(argv, {log, log, true});
  r.wall_s = r.process_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!e.ok()) {
    r.failure = e.describe() + " (see " + log + ")";
    return r;
  }
  const std::string file = dir + "/summary.json";
  const nlohmann::json j = read_json_file(file, "run summary");
  // The scene's own time, without process start and output writing, when it has one.
  if (j.contains("wall_time_s") && j["wall_time_s"].is_number())
    r.wall_s = j["wall_time_s"].get<double>();
  if (c.scene == "ucs") {
    r.q["ucs_MPa"] = json_num(j, "ucs_MPa", file);
    r.q["E_GPa"] = json_num(j, "E_GPa", file);
  } else {
    r.q["peak_cutting_force_N"] = json_num(j, "peak_cutting_force_N", file);
    if (!j.contains("cracks") || !j["cracks"].is_object())
      throw std::runtime_error("accuracy: " + file + " has no 'cracks' object");
    r.q["cracks"] = json_num(j["cracks"], "tensile", file) + json_num(j["cracks"], "shear", file);
    r.q["main_chip_length_mm"] = json_num(j, "main_chip_length_mm", file);
  }
  if (j.contains("steps") && j["steps"].is_number()) r.q["steps"] = j["steps"].get<double>();
  if (j.contains("discs") && j["discs"].is_number()) r.q["discs"] = j["discs"].get<double>();
  return r;
}

std::string set(const std::string& k, double v) { return k + "=" + fmt(v, 6); }

// Adds one case per value; the first value is the group's reference.
void add_group(std::vector<AccuracyCase>& cs, const std::string& group, const std::string& knob,
               const std::string& scene, const std::vector<double>& values,
               const std::vector<std::string>& base,
               const std::function<std::vector<std::string>(double)>& sets) {
  for (double v : values) {
    AccuracyCase c{group, knob, v, scene, base, v == values.front()};
    for (const auto& s : sets(v)) c.sets.push_back(s);
    cs.push_back(c);
  }
}

// The cases. The ucs scene has no timestep knob (run_ucs keeps its own safety factor,
// sim.* keys do not reach it), so the timestep is varied on the collision and the cut.
// Groups that vary speed or timestep share one cached specimen, so that only the knob
// changes; the disc-size groups make their own.
}  // namespace

std::vector<AccuracyCase> accuracy_cases(const AccuracyOptions& a) {
  std::vector<AccuracyCase> cs;
  const bool q = a.quick;
  const auto list = [q](std::vector<double> full, std::vector<double> quick) {
    return q ? quick : full;
  };
  add_group(cs, "collision dt", "sim.dt_safety", "collision", {0.1, 0.2, 0.4, 0.8}, {},
            [](double) { return std::vector<std::string>{}; });
  std::vector<std::string> ucs = {"material=" + a.material};
  // The material's calibration specimen (25 x 50 mm for rock5), not the scene's 50 x 100 mm
  // (4x the discs, 2x the steps); a smaller one in --quick.
  if (q)
    ucs.insert(ucs.end(), {"specimen.width_mm=12", "specimen.height_mm=24"});
  else
    ucs.insert(ucs.end(), {"specimen.width_mm=25", "specimen.height_mm=50"});
  auto ucs_cached = ucs;
  ucs_cached.push_back("specimen.file=" + a.out + "/ucs_specimen.txt");
  add_group(cs, "ucs platen speed", "lab.platen_speed_m_s", "ucs",
            list({0.0125, 0.025, 0.05, 0.1, 0.2, 0.4}, {0.025, 0.05, 0.2}), ucs_cached,
            [](double v) { return std::vector<std::string>{set("lab.platen_speed_m_s", v)}; });
  // Disc size: the material's 0.4-0.6 mm radii scaled, micro parameters unchanged.
  const auto radii = [](const std::string& pre) {
    return [pre](double f) {
      return std::vector<std::string>{set(pre + ".rmin_mm", 0.4 * f),
                                      set(pre + ".rmax_mm", 0.6 * f)};
    };
  };
  add_group(cs, "ucs disc size", "radius scale", "ucs", list({0.6, 0.75, 1.0, 1.33}, {0.75, 1.0}),
            ucs, radii("specimen"));
  // Cut: a 60 x 35 mm block, h = 15 mm, 2 mm penetration, seed 1: scenes/cut.toml as it
  // was when docs/findings/accuracy.md was measured (its block and seed have since moved); a
  // 20 x 10 mm block, h = 4 mm, 0.75 mm in --quick.
  std::vector<std::string> cut = {"material=" + a.material, "seed=1", "output.movie_every_mm=0",
                                  "output.maps_at_mm=[]"};
  if (q)
    cut.insert(cut.end(), {"block.width_mm=20", "block.height_mm=10", "pick.cut_depth_mm=4",
                           "cut.stop_penetration_mm=0.75"});
  else
    cut.insert(cut.end(), {"block.width_mm=60", "block.height_mm=35"});
  auto cut_cached = cut;
  cut_cached.push_back("block.specimen_file=" + a.out + "/cut_specimen.txt");
  add_group(cs, "cut pick speed", "pick.speed_m_s", "cut",
            list({0.1, 0.25, 0.5, 1.0, 2.0}, {0.25, 0.5, 1.0}), cut_cached,
            [](double v) { return std::vector<std::string>{set("pick.speed_m_s", v)}; });
  // dt 0.79 against 0.8: a change with no systematic effect, so its error is the
  // run-to-run (chaotic) noise floor of the cut's quantities.
  add_group(cs, "cut dt", "sim.dt_safety", "cut", list({0.2, 0.4, 0.79, 0.8}, {0.4, 0.79, 0.8}),
            cut_cached, [](double v) { return std::vector<std::string>{set("sim.dt_safety", v)}; });
  if (!q)
    add_group(cs, "cut disc size", "radius scale", "cut", {0.75, 1.0, 1.33}, cut, radii("block"));
  return cs;
}

void compute_accuracy_errors(std::vector<AccuracyResult>& rs) {
  for (AccuracyResult& r : rs) {
    if (r.c.scene == "collision" || !r.failure.empty()) continue;
    const AccuracyResult* ref = nullptr;
    for (const AccuracyResult& o : rs)
      if (o.c.group == r.c.group && o.c.reference && o.failure.empty()) ref = &o;
    if (!ref) continue;
    for (const auto& [k, v] : r.q) {
      if (k == "steps" || k == "discs" || !ref->q.count(k)) continue;
      const double rv = ref->q.at(k);
      r.err[k] = rv != 0 ? std::abs(v - rv) / std::abs(rv) : std::abs(v);
    }
  }
}

std::string accuracy_csv(const std::vector<AccuracyResult>& rs) {
  std::ostringstream f;
  f << "group,knob,value,reference,wall_s,process_s,quantity,measured,rel_error,failure\n";
  for (const AccuracyResult& r : rs) {
    if (!r.failure.empty()) {
      f << r.c.group << "," << r.c.knob << "," << r.c.value << "," << r.c.reference << ","
        << r.wall_s << "," << r.process_s << ",,,," << r.failure << "\n";
      continue;
    }
    for (const auto& [k, v] : r.q)
      f << r.c.group << "," << r.c.knob << "," << r.c.value << "," << r.c.reference << ","
        << r.wall_s << "," << r.process_s << "," << k << "," << v << ","
        << (r.err.count(k) ? fmt(r.err.at(k), 6) : "") << ",\n";
  }
  return f.str();
}

std::string accuracy_markdown(const std::vector<AccuracyResult>& rs, bool quick) {
  std::ostringstream f;
  f << "# rockcut accuracy " << (quick ? "(--quick)" : "(full)") << "\n\n"
    << "Relative error of each quantity against the reference run of its group (marked *: the\n"
    << "slowest/finest), or against the analytical contact time for the collision. Wall time of\n"
    << "the scene's own loop (one thread).\n\n"
    << "| group | knob | value | loop s | process s | quantities (measured / rel. error) "
       "|\n|---|---|---|---|---|---|\n";
  for (const AccuracyResult& r : rs) {
    f << "| " << r.c.group << " | " << r.c.knob << " | " << fmt(r.c.value)
      << (r.c.reference ? " *" : "") << " | " << fmt(r.wall_s, 3) << " | " << fmt(r.process_s, 3)
      << " | ";
    if (!r.failure.empty()) f << "failed: " << r.failure;
    for (const auto& [k, v] : r.q)
      f << k << " " << fmt(v) << (r.err.count(k) ? " (" + fmt(100 * r.err.at(k), 3) + "%)" : "")
        << "; ";
    f << "|\n";
  }
  return f.str();
}

AccuracyRun run_accuracy(const AccuracyOptions& a, std::FILE* log) {
  fs::create_directories(a.out);
  if (!fs::exists(a.scenes + "/ucs.toml") || !fs::exists(a.scenes + "/cut.toml"))
    throw std::runtime_error("accuracy: --scenes " + a.scenes + " has no ucs.toml and cut.toml");
  AccuracyRun run;
  std::vector<AccuracyResult>& rs = run.results;
  const auto t0 = std::chrono::steady_clock::now();
  for (const AccuracyCase& c : accuracy_cases(a)) {
    const std::string dir = a.out + "/case" + std::to_string(rs.size());
    rs.push_back(c.scene == "collision" ? run_collision(c, c.value) : run_scene_case(c, a, dir));
    const AccuracyResult& r = rs.back();
    if (log)
      std::fprintf(log, "%-17s %-22s %-8s loop %8.2f s  process %8.2f s %s\n", c.group.c_str(),
                   c.knob.c_str(), fmt(c.value).c_str(), r.wall_s, r.process_s,
                   r.failure.empty() ? "" : ("failed: " + r.failure).c_str());
    if (log) std::fflush(log);
    if (stop_requested()) {
      run.stop_signal = stop_signal();
      break;
    }
  }
  compute_accuracy_errors(rs);
  write_file_atomic(a.out + "/accuracy.csv", accuracy_csv(rs));
  write_file_atomic(a.out + "/accuracy.md", accuracy_markdown(rs, a.quick));
  run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return run;
}

}  // namespace rockcut
