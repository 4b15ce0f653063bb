// rockcut: the long cut over seeds: means with bootstrap intervals, beside Evans and
// Nishimatsu.
#include "studies/long_cut_study.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <stdexcept>

#include "io/atomic_file.hpp"
#include "io/read_file.hpp"
#include "studies/report_study.hpp"
#include "studies/sweep_run.hpp"

namespace fs = std::filesystem;

namespace rockcut {

namespace {

struct MetricDef {
  const char* key;
  const char* label;
};

// What a linear cutting rig reports, and the run's own checks.
const std::vector<MetricDef>& metric_defs() {
  static const std::vector<MetricDef> d = {
      {"long_cut.mean_force_N", "mean Fc [N/m]"},
      {"long_cut.mean_peak_force_N", "mean peak Fc [N/m]"},
      {"long_cut.peak_to_mean", "peak / mean"},
      {"long_cut.peaks", "force peaks"},
      {"long_cut.mean_peak_spacing_mm", "peak spacing [mm]"},
      {"long_cut.chips", "chips"},
      {"specific_energy.work_MJ_per_m3", "SE: work / volume [MJ/m3]"},
      {"specific_energy.force_over_section_MJ_per_m3", "mean Fc / (h t) [MJ/m3]"},
      {"cut_area_mm2", "removed area [mm2]"},
      {"cracks.total", "cracks"},
      {"energy.balance_error_over_boundary_work", "energy balance error"},
      {"travel_mm", "travel [mm]"},
      {"wall_time_s", "run time [s]"},
  };
  return d;
}

double value_at(const std::map<std::string, double>& flat, const std::string& key) {
  const auto it = flat.find(key);
  return it == flat.end() ? NAN : it->second;
}

void finish(LongCutMetric& m, const BootstrapOptions& o) {
  SeedSample s;
  s.num = m.seeds;
  m.mean = sample_statistic(s);
  m.sd = sample_sd(s);
  m.ci = m.seeds.size() >= 2 ? percentile_interval(bootstrap_statistics({s}, o), o.level)
                             : Interval{m.mean, m.mean};
}

std::string fmt(double v) { return std::isfinite(v) ? format_g(v, 3) : "n/a"; }

}  // namespace

std::string default_long_cut_scene() {
  if (fs::exists("scenes/cut-long.toml")) return fs::absolute("scenes/cut-long.toml").string();
  return std::string(ROCKCUT_SOURCE_DIR) + "/scenes/cut-long.toml";
}

LongCutStudy long_cut_stats(const std::vector<nlohmann::json>& summaries,
                            const std::vector<int>& seeds, const BootstrapOptions& o) {
  LongCutStudy r;
  r.seeds_done = seeds;
  std::vector<std::map<std::string, double>> flat;
  for (const auto& j : summaries) {
    std::map<std::string, double> f;
    for (const auto& [k, v] : flatten_numeric(j)) f[k] = v;
    flat.push_back(f);
  }
  if (!flat.empty()) {
    r.evans_per_m = value_at(flat[0], "analytical.evans_N_per_m");
    r.nishimatsu_per_m = value_at(flat[0], "analytical.nishimatsu_N_per_m");
  }
  // A material without calibrated strengths has no estimate (NaN) in every summary.
  const auto same = [](double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); };
  for (size_t k = 1; k < flat.size(); ++k)
    if (!same(value_at(flat[k], "analytical.evans_N_per_m"), r.evans_per_m))
      throw std::runtime_error("long-cut study: seed " + std::to_string(seeds[k]) +
                               "'s Evans force differs from seed " + std::to_string(seeds[0]) +
                               "'s: the runs are not one rock and pick");
  for (const MetricDef& d : metric_defs()) {
    LongCutMetric m{d.key, d.label, {}, 0, 0, {}};
    for (const auto& f : flat)
      if (std::isfinite(value_at(f, d.key))) m.seeds.push_back(value_at(f, d.key));
    r.metrics.push_back(m);
  }
  // The ratios to the analytical forces, per seed (the estimates are the same every seed).
  const struct {
    const char *key, *label, *of;
    double by;
  } ratios[] = {
      {"mean_force_over_evans", "mean Fc / Evans", "long_cut.mean_force_N", r.evans_per_m},
      {"mean_peak_over_evans", "mean peak Fc / Evans", "long_cut.mean_peak_force_N", r.evans_per_m},
      {"mean_force_over_nishimatsu", "mean Fc / Nishimatsu", "long_cut.mean_force_N",
       r.nishimatsu_per_m},
      {"mean_peak_over_nishimatsu", "mean peak Fc / Nishimatsu", "long_cut.mean_peak_force_N",
       r.nishimatsu_per_m},
  };
  for (const auto& q : ratios) {
    LongCutMetric m{q.key, q.label, {}, 0, 0, {}};
    if (q.by > 0)
      for (const auto& f : flat)
        if (std::isfinite(value_at(f, q.of))) m.seeds.push_back(value_at(f, q.of) / q.by);
    r.metrics.push_back(m);
  }
  for (auto& m : r.metrics) finish(m, o);
  return r;
}

std::vector<LongCutEffect> long_cut_effects(const LongCutStudy& ref, const LongCutStudy& s,
                                            const BootstrapOptions& o) {
  static const char* const compared[] = {
      "long_cut.mean_force_N",          "long_cut.mean_peak_force_N",
      "long_cut.peak_to_mean",          "long_cut.chips",
      "specific_energy.work_MJ_per_m3", "cracks.total",
      "long_cut.mean_peak_spacing_mm"};
  std::vector<LongCutEffect> out;
  for (const char* key : compared) {
    const LongCutMetric *a = nullptr, *b = nullptr;
    for (const auto& m : ref.metrics)
      if (m.key == key) a = &m;
    for (const auto& m : s.metrics)
      if (m.key == key) b = &m;
    if (!a || !b) continue;
    SeedSample sa, sb;
    sa.num = a->seeds, sb.num = b->seeds;
    out.push_back({key, b->label, compare_groups({sa}, {sb}, o)});
  }
  return out;
}

LongCutStudy read_long_cut_json(const std::string& path) {
  const nlohmann::json j = read_json_file(path, "a long-cut study's results");
  LongCutStudy r;
  try {
    r.seeds = j.at("seeds_asked").get<int>();
    r.seeds_done = j.at("seeds_done").get<std::vector<int>>();
    for (const auto& [key, m] : j.at("metrics").items()) {
      LongCutMetric x{
          key, m.at("label").get<std::string>(), m.at("seeds").get<std::vector<double>>(), 0, 0,
          {}};
      for (double v : x.seeds)
        if (!std::isfinite(v)) throw std::runtime_error("metric " + key + ": a seed is not finite");
      finish(x, BootstrapOptions{});
      r.metrics.push_back(x);
    }
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": not a long-cut study's results: " + json_error_text(e));
  }
  return r;
}

LongCutStudy run_long_cut_study(const std::string& out_dir, const std::string& scene, int seeds,
                                const std::vector<std::string>& sets, SweepOptions o,
                                const std::string& against) {
  const auto t0 = std::chrono::steady_clock::now();
  // Read first, so that a wrong folder fails before hours of runs.
  const LongCutStudy ref =
      against.empty() ? LongCutStudy{} : read_long_cut_json(against + "/long_cut.json");
  SweepTable t;
  t.file = "long-cut study";
  t.columns = {"seed"};
  for (int k = 1; k <= seeds; ++k) {
    SweepRow row;
    row.name = "s" + std::to_string(k);
    row.scene = fs::absolute(scene).lexically_normal().string();
    row.cells = {std::to_string(k)};
    row.sets = {{"seed", row.cells[0]}};
    for (const std::string& kv : sets) {
      const size_t eq = kv.find('=');
      if (eq == std::string::npos) throw std::runtime_error("--set " + kv + ": expected key=value");
      if (kv.substr(0, eq) == "seed")
        throw std::runtime_error("--set " + kv + ": the long-cut study sets the seed itself");
      row.sets.emplace_back(kv.substr(0, eq), kv.substr(eq + 1));
    }
    t.rows.push_back(row);
  }
  o.out_dir = (fs::path(out_dir) / "runs").string();
  check_sweep_rows(t, o);
  const SweepResult sw = run_sweep(t, o);
  if (sw.stopped) {  // no table of a part of the seeds; the same command resumes
    remove_outputs(out_dir, {"long_cut.json", "long_cut.md"});
    write_sweep_csv(t, o);
    LongCutStudy r;
    r.seeds = seeds;
    r.sweep = sw;
    return r;
  }
  std::vector<nlohmann::json> sums;
  std::vector<int> done;
  for (size_t k = 0; k < t.rows.size(); ++k) {
    if (sw.rows[k].status != RowStatus::kDone && sw.rows[k].status != RowStatus::kSkipped) continue;
    const std::string p = sweep_row_dir(o, t.rows[k]) + "/summary.json";
    sums.push_back(read_json_file(p, "a long-cut run's summary"));
    done.push_back(int(k) + 1);
  }
  LongCutStudy r = long_cut_stats(sums, done);
  r.seeds = seeds;
  r.sweep = sw;
  if (!against.empty()) r.against = against, r.effects = long_cut_effects(ref, r);
  write_sweep_csv(t, o);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  write_file_atomic((fs::path(out_dir) / "long_cut.json").string(), long_cut_json(r).dump(2));
  write_file_atomic((fs::path(out_dir) / "long_cut.md").string(), long_cut_markdown(r));
  return r;
}

nlohmann::json long_cut_json(const LongCutStudy& s) {
  auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); };
  nlohmann::json m = nlohmann::json::object();
  for (const auto& x : s.metrics)
    m[x.key] = {{"label", x.label},    {"mean", num(x.mean)},
                {"sd", num(x.sd)},     {"ci95", {num(x.ci.lo), num(x.ci.hi)}},
                {"n", x.seeds.size()}, {"seeds", x.seeds}};
  nlohmann::json eff = nlohmann::json::array();
  for (const auto& x : s.effects) {
    const Effect& e = x.effect;
    eff.push_back({{"metric", x.key},
                   {"reference", num(e.ref)},
                   {"this", num(e.other)},
                   {"diff", num(e.diff)},
                   {"diff_ci95", {num(e.diff_ci.lo), num(e.diff_ci.hi)}},
                   {"relative", num(e.rel)},
                   {"relative_ci95", {num(e.rel_ci.lo), num(e.rel_ci.hi)}},
                   {"seeds", {e.n_ref, e.n_other}},
                   {"seeds_needed_80pct_power", num(e.seeds_needed)},
                   {"verdict", verdict_text(e)}});
  }
  return {{"seeds_asked", s.seeds},
          {"against", s.against},
          {"effects", eff},
          {"seeds_done", s.seeds_done},
          {"evans_N_per_m", num(s.evans_per_m)},
          {"nishimatsu_N_per_m", num(s.nishimatsu_per_m)},
          {"interval", "95 % percentile bootstrap of the mean over the seeds"},
          {"metrics", m},
          {"failed_runs", s.sweep.failed},
          {"seconds", s.seconds}};
}

std::string long_cut_markdown(const LongCutStudy& s) {
  std::string md = "# Long cut over seeds\n\n" + std::to_string(s.seeds_done.size()) + " of " +
                   std::to_string(s.seeds) +
                   " seeds finished. Each value is the mean over the seeds with its 95 % "
                   "percentile bootstrap interval; sd is one seed's spread. Evans: " +
                   fmt(s.evans_per_m) + " N/m, Nishimatsu: " + fmt(s.nishimatsu_per_m) +
                   " N/m (3D forces over the shank width).\n\n";
  md += "| quantity | mean | 95 % interval | sd | seeds |\n|---|---|---|---|---|\n";
  for (const auto& m : s.metrics)
    md += "| " + m.label + " | " + fmt(m.mean) + " | [" + fmt(m.ci.lo) + ", " + fmt(m.ci.hi) +
          "] | " + fmt(m.sd) + " | " + std::to_string(m.seeds.size()) + " |\n";
  if (!s.effects.empty()) {
    md += "\n## Against " + s.against +
          "\n\nThe change from that study (reference) to this one, with its 95 % percentile "
          "bootstrap interval over the seeds, and the seeds a case that would resolve a change "
          "of that size (80 % power, alpha 0.05).\n\n| quantity | reference | this | change | "
          "relative (95 % CI) | seeds / needed | verdict |\n|---|---|---|---|---|---|---|\n";
    for (const auto& x : s.effects) {
      const Effect& e = x.effect;
      md += "| " + x.label + " | " + fmt(e.ref) + " | " + fmt(e.other) + " | " + fmt(e.diff) +
            " [" + fmt(e.diff_ci.lo) + ", " + fmt(e.diff_ci.hi) + "] | " + fmt(100 * e.rel) +
            " % [" + fmt(100 * e.rel_ci.lo) + ", " + fmt(100 * e.rel_ci.hi) + "] | " +
            std::to_string(std::min(e.n_ref, e.n_other)) + " / " + fmt(e.seeds_needed) + " | " +
            verdict_text(e) + " |\n";
    }
  }
  if (s.seeds_done.size() < 3)
    md += "\nFewer than 3 seeds: the intervals are not to be trusted (docs/user/studies.md).\n";
  return md;
}

}  // namespace rockcut
