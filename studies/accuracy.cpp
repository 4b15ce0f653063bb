// rockcut: accuracy against run time (see accuracy.hpp).
#include "studies/accuracy.hpp"

#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <thread>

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

// The quantities of one finished scene run, from its summary.json.
void read_case_summary(AccuracyResult& r, const std::string& dir) {
  const std::string file = dir + "/summary.json";
  const nlohmann::json j = read_json_file(file, "run summary");
  // The scene's own time, without process start and output writing, when it has one.
  if (j.contains("wall_time_s") && j["wall_time_s"].is_number())
    r.wall_s = j["wall_time_s"].get<double>();
  if (r.c.scene == "ucs") {
    r.q["ucs_MPa"] = json_num(j, "ucs_MPa", file);
    r.q["E_GPa"] = json_num(j, "E_GPa", file);
  } else {
    r.q["peak_cutting_force_N"] = json_num(j, "peak_cutting_force_N", file);
    if (!j.contains("cracks") || !j["cracks"].is_object())
      throw std::runtime_error("accuracy: " + file + " has no 'cracks' object");
    r.q["cracks"] = json_num(j["cracks"], "tensile", file) + json_num(j["cracks"], "shear", file);
    r.q["main_chip_length_mm"] = json_num(j, "main_chip_length_mm", file);
    r.q["mean_cutting_force_N"] = json_num(j, "mean_cutting_force_N", file);
    r.q["outlined_chip_length_mm"] = json_num(j, "outlined_chip_length_mm", file);
  }
  if (j.contains("steps") && j["steps"].is_number()) r.q["steps"] = j["steps"].get<double>();
  if (j.contains("discs") && j["discs"].is_number()) r.q["discs"] = j["discs"].get<double>();
}

// A run is reused when its folder's marker (written once it finished) holds the same
// arguments, so that a killed study resumes. The program's own path is left out of the
// comparison: a rebuilt binary in another folder may resume. A marker that is no such
// record stops the study, naming the file.
constexpr const char* kMarker = "/accuracy_run.json";

std::optional<double> finished_run(const std::string& dir, const std::vector<std::string>& args) {
  const std::string file = dir + kMarker;
  if (!fs::exists(file)) return std::nullopt;
  const nlohmann::json j = read_json_file(file, "accuracy run marker");
  if (!j.contains("args") || !j["args"].is_array() || !j.contains("process_s") ||
      !j["process_s"].is_number())
    throw std::runtime_error("accuracy: " + file +
                             " is not a run marker (no 'args' list and 'process_s'); remove it");
  if (j["args"] != nlohmann::json(args)) return std::nullopt;
  return j["process_s"].get<double>();
}

AccuracyResult run_scene_case(const AccuracyCase& c, const AccuracyOptions& a,
                              const std::string& dir) {
  AccuracyResult r;
  r.c = c;
  fs::create_directories(dir);
  const std::string scene = a.scenes + "/" + c.scene + ".toml";
  std::vector<std::string> args = {"run", scene, "--out", dir, "--quiet", "--threads", "1"};
  for (const auto& s : c.sets) args.insert(args.end(), {"--set", s});
  if (const auto process_s = finished_run(dir, args)) {
    r.process_s = *process_s;
    r.reused = true;
    read_case_summary(r, dir);
    return r;
  }
  fs::remove(dir + kMarker);
  std::vector<std::string> argv = {self_executable()};
  argv.insert(argv.end(), args.begin(), args.end());
  const std::string log = dir + "/child.log";
  const auto t0 = std::chrono::steady_clock::now();
  const ChildExit e = run_child(argv, {log, log, true});
  r.wall_s = r.process_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!e.ok()) {
    r.failure = e.describe() + " (see " + log + ")";
    return r;
  }
  read_case_summary(r, dir);
  write_file_atomic(dir + kMarker,
                    nlohmann::json{{"args", args}, {"process_s", r.process_s}}.dump(1) + "\n");
  return r;
}

std::string set(const std::string& k, double v) { return k + "=" + fmt(v, 6); }

std::vector<AccuracyCase> only_groups(const std::vector<AccuracyCase>& cs,
                                      const std::vector<std::string>& groups) {
  if (groups.empty()) return cs;
  std::vector<AccuracyCase> out;
  for (const std::string& g : groups) {
    bool found = false;
    for (const AccuracyCase& c : cs)
      if (c.group == g) out.push_back(c), found = true;
    if (found) continue;
    std::string names;
    for (const AccuracyCase& c : cs)
      if (names.find("'" + c.group + "'") == std::string::npos)
        names += (names.empty() ? "" : ", ") + ("'" + c.group + "'");
    throw std::runtime_error("accuracy: --group '" + g + "' is none of " + names);
  }
  return out;
}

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
  // Down to the paper's feed rate, 1 m/min (6x the steps of 0.1 m/s): the reference.
  add_group(cs, "cut pick speed", "pick.speed_m_s", "cut",
            list({1.0 / 60.0, 0.1, 0.25, 0.5, 1.0, 2.0}, {0.25, 0.5, 1.0}), cut_cached,
            [](double v) { return std::vector<std::string>{set("pick.speed_m_s", v)}; });
  // dt 0.79 against 0.8: a change with no systematic effect, so its error is the
  // run-to-run (chaotic) noise floor of the cut's quantities.
  add_group(cs, "cut dt", "sim.dt_safety", "cut", list({0.2, 0.4, 0.79, 0.8}, {0.4, 0.79, 0.8}),
            cut_cached, [](double v) { return std::vector<std::string>{set("sim.dt_safety", v)}; });
  if (!q)
    add_group(cs, "cut disc size", "radius scale", "cut", {0.75, 1.0, 1.33}, cut, radii("block"));
  return only_groups(cs, a.groups);
}

std::vector<std::string> accuracy_seed_sets(const AccuracyCase& c, int seed) {
  if (seed == 1) return c.sets;
  const std::string tag = "-s" + std::to_string(seed);
  std::vector<std::string> out;
  bool seeded = false;
  for (const std::string& kv : c.sets) {
    const std::string key = kv.substr(0, kv.find('='));
    if (key == "seed") {
      out.push_back("seed=" + std::to_string(seed)), seeded = true;
    } else if ((key == "specimen.file" || key == "block.specimen_file") && kv.size() > 4 &&
               kv.compare(kv.size() - 4, 4, ".txt") == 0) {
      out.push_back(kv.substr(0, kv.size() - 4) + tag + ".txt");  // one cached specimen a seed
    } else {
      out.push_back(kv);
    }
  }
  if (!seeded) out.push_back("seed=" + std::to_string(seed));
  return out;
}

AccuracyResult combine_seeds(const std::vector<AccuracyResult>& runs,
                             const std::vector<int>& seeds) {
  AccuracyResult r;
  if (runs.empty()) return r;
  r.c = runs.front().c;
  int ok = 0;
  for (size_t k = 0; k < runs.size(); ++k) {
    const AccuracyResult& x = runs[k];
    const int seed = k < seeds.size() ? seeds[k] : int(k) + 1;
    if (!x.failure.empty()) {
      r.failure += (r.failure.empty() ? "" : "; ") +
                   (runs.size() > 1 ? "seed " + std::to_string(seed) + ": " : "") + x.failure;
      continue;
    }
    ++ok;
    r.seed_ids.push_back(seed);
    r.seed_wall_s.push_back(x.wall_s);
    r.wall_s += x.wall_s, r.process_s += x.process_s;
    for (const auto& [key, v] : x.q) r.per_seed[key].push_back(v);
  }
  if (ok == 0) {
    r.wall_s = runs.front().wall_s, r.process_s = runs.front().process_s;
    return r;
  }
  r.wall_s /= ok, r.process_s /= ok;
  for (const auto& [key, v] : r.per_seed) {
    double sum = 0;
    for (double x : v) sum += x;
    r.q[key] = sum / double(v.size());
  }
  // The collision's error is against the analytical value, not a reference run.
  if (runs.size() == 1) r.err = runs.front().err;
  return r;
}

namespace {

// The mean's 95 % t interval of every quantity a setting has two seeds or more of.
void mean_intervals(AccuracyResult& r) {
  for (const auto& [k, v] : r.per_seed) {
    if (v.size() < 2) continue;
    const SeedSample s{v, {}};
    const double half = student_t_975(int(v.size()) - 1) * sample_sd(s) / std::sqrt(v.size());
    r.ci[k] = {r.q.at(k) - half, r.q.at(k) + half};
  }
}

bool compared(const std::string& k) { return k != "steps" && k != "discs"; }

std::string interval(const Interval& i, double scale = 1) {
  return "[" + fmt(scale * i.lo, 3) + ", " + fmt(scale * i.hi, 3) + "]";
}

}  // namespace

void compute_accuracy_errors(std::vector<AccuracyResult>& rs, const BootstrapOptions& o) {
  for (AccuracyResult& r : rs) {
    mean_intervals(r);
    if (r.c.scene == "collision" || !r.failure.empty()) continue;
    const AccuracyResult* ref = nullptr;
    for (const AccuracyResult& x : rs)
      if (x.c.group == r.c.group && x.c.reference && x.failure.empty()) ref = &x;
    if (!ref) continue;
    for (const auto& [k, v] : r.q) {
      if (!compared(k) || !ref->q.count(k)) continue;
      const double rv = ref->q.at(k);
      r.err[k] = rv != 0 ? std::abs(v - rv) / std::abs(rv) : std::abs(v);
      // Independent groups, though a group's settings share each seed's specimen: pairing
      // would give narrower intervals, but the runs part ways chaotically within a cut.
      if (&r != ref && r.per_seed.count(k) && ref->per_seed.count(k) &&
          r.per_seed.at(k).size() > 1 && ref->per_seed.at(k).size() > 1)
        r.diff[k] = compare_groups(SeedGroup{SeedSample{ref->per_seed.at(k), {}}},
                                   SeedGroup{SeedSample{r.per_seed.at(k), {}}}, o);
    }
  }
}

std::string accuracy_csv(const std::vector<AccuracyResult>& rs) {
  std::ostringstream f;
  f << "group,knob,value,reference,wall_s,process_s,quantity,measured,rel_error,seeds,"
       "mean_ci95_lo,mean_ci95_hi,diff,diff_ci95_lo,diff_ci95_hi,rel_diff,rel_diff_ci95_lo,"
       "rel_diff_ci95_hi,failure\n";
  auto opt = [](bool have, double v) { return have && std::isfinite(v) ? fmt(v, 6) : ""; };
  for (const AccuracyResult& r : rs) {
    const std::string head = r.c.group + "," + r.c.knob + "," + fmt(r.c.value, 6) + "," +
                             (r.c.reference ? "1" : "0") + "," + fmt(r.wall_s, 6) + "," +
                             fmt(r.process_s, 6) + ",";
    if (!r.failure.empty() && r.q.empty()) {
      f << head << ",,,,,,,,,,,," << r.failure << "\n";
      continue;
    }
    for (const auto& [k, v] : r.q) {
      const bool ci = r.ci.count(k), d = r.diff.count(k);
      const Interval m = ci ? r.ci.at(k) : Interval{};
      const Effect e = d ? r.diff.at(k) : Effect{};
      f << head << k << "," << fmt(v, 6) << "," << (r.err.count(k) ? fmt(r.err.at(k), 6) : "")
        << "," << (r.per_seed.count(k) ? r.per_seed.at(k).size() : size_t(1)) << ","
        << opt(ci, m.lo) << "," << opt(ci, m.hi) << "," << opt(d, e.diff) << ","
        << opt(d, e.diff_ci.lo) << "," << opt(d, e.diff_ci.hi) << "," << opt(d, e.rel) << ","
        << opt(d, e.rel_ci.lo) << "," << opt(d, e.rel_ci.hi) << "," << r.failure << "\n";
    }
  }
  return f.str();
}

std::string accuracy_seeds_csv(const std::vector<AccuracyResult>& rs) {
  std::ostringstream f;
  f << "group,knob,value,reference,seed,wall_s,quantity,measured\n";
  for (const AccuracyResult& r : rs)
    for (size_t s = 0; s < r.seed_ids.size(); ++s)
      for (const auto& [k, v] : r.per_seed)
        if (s < v.size())
          f << r.c.group << "," << r.c.knob << "," << fmt(r.c.value, 6) << "," << r.c.reference
            << "," << r.seed_ids[s] << "," << fmt(r.seed_wall_s.at(s), 6) << "," << k << ","
            << fmt(v[s], 6) << "\n";
  return f.str();
}

// "cracks 150 (25%)"; with seeds "cracks 150 [140, 160] (25%; -25 % [-30, -20] %)".
static std::string quantity_cell(const AccuracyResult& r, const std::string& k, double v) {
  std::string s = k + " " + fmt(v) + (r.ci.count(k) ? " " + interval(r.ci.at(k)) : "");
  if (r.err.count(k)) {
    s += " (" + fmt(100 * r.err.at(k), 3) + "%";
    if (r.diff.count(k)) {
      const Effect& e = r.diff.at(k);
      s += "; " + (std::isfinite(e.rel)
                       ? fmt(100 * e.rel, 3) + " % " + interval(e.rel_ci, 100) + " %"
                       : fmt(e.diff, 3) + " " + interval(e.diff_ci));
    }
    s += ")";
  }
  return s + "; ";
}

std::string accuracy_markdown(const std::vector<AccuracyResult>& rs, bool quick, int jobs) {
  std::ostringstream f;
  bool seeded = false;
  for (const AccuracyResult& r : rs) seeded = seeded || r.seed_ids.size() > 1;
  f << "# rockcut accuracy " << (quick ? "(--quick)" : "(full)") << "\n\n"
    << "Relative error of each quantity against the reference run of its group (marked *: the\n"
    << "slowest/finest), or against the analytical contact time for the collision. Wall time of\n"
    << "the scene's own loop (one thread"
    << (jobs > 1 ? ", " + std::to_string(jobs) + " runs at once" : std::string()) << ").\n\n";
  if (seeded)
    f << "Several seeds a setting: each quantity is the mean over the seeds with its 95 % t\n"
      << "interval [lo, hi]; in brackets after the error, the change against the reference's\n"
      << "mean relative to it, with its 95 % percentile bootstrap interval over the seeds.\n"
      << "Times are the seeds' means.\n\n";
  f << "| group | knob | value | seeds | loop s | process s | quantities (measured / rel. error) "
       "|\n|---|---|---|---|---|---|---|\n";
  for (const AccuracyResult& r : rs) {
    f << "| " << r.c.group << " | " << r.c.knob << " | " << fmt(r.c.value)
      << (r.c.reference ? " *" : "") << " | " << std::max<size_t>(1, r.seed_ids.size()) << " | "
      << fmt(r.wall_s, 3) << " | " << fmt(r.process_s, 3) << " | ";
    if (!r.failure.empty()) f << "failed: " << r.failure << "; ";
    for (const auto& [k, v] : r.q) f << quantity_cell(r, k, v);
    f << "|\n";
  }
  return f.str();
}

namespace {

// One run of the study: a case's seed, in its own folder.
struct AccuracyTask {
  size_t case_index = 0;
  int seed = 1;
  AccuracyCase c;  // with the seed's overrides
  std::string dir;
  std::optional<AccuracyResult> result;  // empty until it ran
};

std::vector<AccuracyTask> accuracy_tasks(const std::vector<AccuracyCase>& cases,
                                         const AccuracyOptions& a) {
  std::vector<AccuracyTask> ts;
  for (size_t k = 0; k < cases.size(); ++k) {
    const std::string dir = a.out + "/case" + std::to_string(k);
    // The collision has no specimen: one run whatever --seeds says.
    const int seeds = cases[k].scene == "collision" ? 1 : a.seeds;
    for (int seed = 1; seed <= seeds; ++seed) {
      AccuracyTask t;
      t.case_index = k, t.seed = seed, t.c = cases[k];
      t.c.sets = accuracy_seed_sets(cases[k], seed);
      t.dir = seed == 1 ? dir : dir + "-s" + std::to_string(seed);
      ts.push_back(std::move(t));
    }
  }
  return ts;
}

void log_run(std::FILE* log, const AccuracyTask& t, const AccuracyOptions& a) {
  if (!log) return;
  const AccuracyResult& r = *t.result;
  const std::string seed =
      a.seeds > 1 && t.c.scene != "collision" ? "seed " + std::to_string(t.seed) : std::string();
  std::fprintf(log, "%-17s %-22s %-8s %s loop %8.2f s  process %8.2f s %s%s\n", t.c.group.c_str(),
               t.c.knob.c_str(), fmt(t.c.value).c_str(), seed.c_str(), r.wall_s, r.process_s,
               r.reused ? "(done before, reused) " : "",
               r.failure.empty() ? "" : ("failed: " + r.failure).c_str());
  std::fflush(log);
}

// Runs the tasks on `jobs` threads, each waiting on one child at a time. A stop signal or
// an error lets the running runs end and starts no more; the first error is rethrown.
void run_tasks(std::vector<AccuracyTask>& ts, const AccuracyOptions& a, std::FILE* log) {
  std::atomic<size_t> next{0};
  std::atomic<bool> failed{false};
  std::mutex m;
  std::exception_ptr error;
  const auto worker = [&] {
    while (!failed && !stop_requested()) {
      const size_t k = next++;
      if (k >= ts.size()) return;
      AccuracyTask& t = ts[k];
      try {
        AccuracyResult r = t.c.scene == "collision" ? run_collision(t.c, t.c.value)
                                                    : run_scene_case(t.c, a, t.dir);
        const std::lock_guard<std::mutex> lock(m);
        t.result = std::move(r);
        log_run(log, t, a);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(m);
        if (!error) error = std::current_exception();
        failed = true;
      }
    }
  };
  const int jobs = std::max(1, std::min<int>(a.jobs, int(ts.size())));
  std::vector<std::thread> pool;
  for (int k = 1; k < jobs; ++k) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace

AccuracyRun run_accuracy(const AccuracyOptions& a, std::FILE* log) {
  fs::create_directories(a.out);
  if (!fs::exists(a.scenes + "/ucs.toml") || !fs::exists(a.scenes + "/cut.toml"))
    throw std::runtime_error("accuracy: --scenes " + a.scenes + " has no ucs.toml and cut.toml");
  if (a.seeds < 1) throw std::runtime_error("accuracy: --seeds must be 1 or more");
  if (a.jobs < 1) throw std::runtime_error("accuracy: --jobs must be 1 or more");
  AccuracyRun run;
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<AccuracyCase> cases = accuracy_cases(a);
  std::vector<AccuracyTask> ts = accuracy_tasks(cases, a);
  run_tasks(ts, a, log);
  run.tasks = int(ts.size());
  if (stop_requested()) {
    // Outputs are complete or absent: no table of the settings and seeds that finished
    // (the same command reuses those runs).
    run.stop_signal = stop_signal();
    for (const AccuracyTask& t : ts) run.runs += t.result.has_value();
    remove_outputs(a.out, {"accuracy.csv", "accuracy_seeds.csv", "accuracy.md", "accuracy.png"});
    return run;
  }
  // Every setting is reported with the seeds that ran.
  for (size_t k = 0; k < cases.size(); ++k) {
    std::vector<AccuracyResult> runs;
    std::vector<int> ids;
    for (const AccuracyTask& t : ts)
      if (t.case_index == k && t.result) runs.push_back(*t.result), ids.push_back(t.seed);
    if (runs.empty()) continue;
    run.runs += int(runs.size());
    run.results.push_back(combine_seeds(runs, ids));
    run.results.back().c = cases[k];
  }
  std::vector<AccuracyResult>& rs = run.results;
  compute_accuracy_errors(rs);
  write_file_atomic(a.out + "/accuracy.csv", accuracy_csv(rs));
  write_file_atomic(a.out + "/accuracy_seeds.csv", accuracy_seeds_csv(rs));
  write_file_atomic(a.out + "/accuracy.md", accuracy_markdown(rs, a.quick, a.jobs));
  run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return run;
}

}  // namespace rockcut
