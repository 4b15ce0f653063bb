// rockcut: the corner-radius and rock-strength studies: tables, statistics, trends.
#include "studies/report_study.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "io/atomic_file.hpp"
#include "io/config.hpp"
#include "io/read_file.hpp"
#include "setup/material_io.hpp"
#include "studies/paper_reference.hpp"
#include "studies/sweep_run.hpp"

namespace fs = std::filesystem;

namespace rockcut {

// A study reads no term of the energy budget, and the ledger costs a tenth of a cut's
// instructions (it changes no bit of the cut): off, as the movie is, unless --set asks.
std::vector<std::string> study_quick_sets() {
  return {"block.width_mm=30",           "block.height_mm=14",      "pick.cut_depth_mm=6",
          "cut.stop_penetration_mm=1.0", "output.maps_at_mm=[1.0]", "output.movie_every_mm=0",
          "output.energy=false"};
}

namespace {

std::vector<std::string> base_sets(bool quick) {
  if (quick) return study_quick_sets();
  return {"cut.stop_penetration_mm=" + std::to_string(paper::kStudyPenetration_mm),
          "output.maps_at_mm=[2.0]", "output.movie_every_mm=0", "output.energy=false"};
}

std::string fmt(double v, int prec = 3) { return format_g(v, prec); }

}  // namespace

StudySpec corner_radius_study(const std::string& scene, const std::string& material, int seeds,
                              bool quick) {
  StudySpec s{"corner-radius", scene, {}, seeds, quick, base_sets(quick)};
  for (double r : paper::kCornerRadii_mm) s.cases.push_back({"r" + fmt(r), r, 5, material});
  return s;
}

StudySpec rock_strength_study(const std::string& scene, const std::vector<std::string>& materials,
                              int seeds, bool quick) {
  if (materials.size() != 5) throw std::runtime_error("rock-strength study: expected 5 materials");
  StudySpec s{"rock-strength", scene, {}, seeds, quick, base_sets(quick)};
  for (int k = 0; k < 5; ++k)
    s.cases.push_back(
        {"rock" + std::to_string(k + 1), paper::kRockStudyCornerRadius_mm, k + 1, materials[k]});
  return s;
}

std::vector<std::string> rock_materials(const std::string& out_dir, std::string* note,
                                        const std::string& suffix) {
  std::vector<std::string> found;
  for (int k = 1; k <= 5; ++k) {
    try {
      found.push_back(find_material("rock" + std::to_string(k) + suffix));
    } catch (const std::exception&) {
      if (!suffix.empty()) throw;  // asked for by name: no provisional stand-in
      break;
    }
  }
  if (found.size() == 5) {
    if (note) note->clear();
    return found;
  }
  // Provisional: rock 5 about the paper's scale, the others by Table 1's ratios.
  std::vector<std::string> out;
  const fs::path dir = fs::path(out_dir) / "materials";
  fs::create_directories(dir);
  for (int k = 1; k <= 5; ++k) {
    const double f = paper::kTable1Scale[k - 1] / paper::kTable1Scale[4];
    Material m;
    m.name = "prov" + std::to_string(k);
    m.density = 2700.0;
    m.kn = 8.0e10 * f;
    m.ks = m.kn / 2.5;
    m.mu = 0.5;
    m.bond = BondModel::kContact;
    m.tn_mean = 6.0e4 * f, m.tn_std = 1.5e4 * f, m.ts_mean = 1.2e5 * f, m.ts_std = 3.0e4 * f;
    SpecimenSpec spec;
    spec.rmin = 0.4e-3, spec.rmax = 0.6e-3, spec.porosity = 0.16;
    const std::string p = (dir / (m.name + ".toml")).string();
    save_material(p, m, spec);
    out.push_back(p);
  }
  if (note)
    *note =
        "materials/rock1..5.toml were not all found (" + std::to_string(found.size()) +
        " found): the rock-strength results use PROVISIONAL, UNCALIBRATED materials prov1..prov5 "
        "(stiffness and bond strengths scaled 1 : 1.5 : 2 : 3 : 4 as in Table 1), written to " +
        dir.string();
  return out;
}

// A --set of one of the study table's own columns replaces that column's value in every
// row, so that sweep.csv shows what ran; the columns the study varies cannot be set.
static std::string checked_column_set(const StudySpec& s, const std::string& key,
                                      const std::string& value) {
  const std::string varied = s.kind == "rock-strength" ? "material" : "pick.corner_radius_mm";
  if (key == "seed" || key == "block.specimen_file" || key == varied)
    throw std::runtime_error(
        "--set " + key + "=" + value + ": the " + s.kind + " study sets " + key + " itself" +
        (key == "material" ? " (use --material-suffix for another variant of the rocks)" : ""));
  return value;
}

void check_scene_material(const StudySpec& s) {
  const Config cfg = load_config(s.scene, {});
  if (std::find(cfg.given.begin(), cfg.given.end(), "material") == cfg.given.end()) return;
  const std::string& mat = cfg.str("material");
  for (const StudyCase& c : s.cases)
    if (c.material == mat || fs::path(c.material).stem() == mat) return;
  for (const std::string& kv : s.sets)
    if (kv.rfind("material=", 0) == 0) return;  // --set material= names the rock
  const std::string study_rock =
      s.cases.empty() ? std::string() : fs::path(s.cases.back().material).stem().string();
  throw std::runtime_error(
      s.scene + ": material = \"" + mat + "\", but the " + s.kind +
      " study sets the rock of every run itself (here " + study_rock +
      "): ask for a variant of the rocks with --material-suffix (e.g. -pb for rock1-pb ... "
      "rock5-pb)" +
      (s.kind == "corner-radius" ? " or --set material=NAME" : ""));
}

SweepTable study_table(const StudySpec& s, const std::string& out_dir) {
  SweepTable t;
  t.file = s.kind + " study";
  t.columns = {"seed", "material", "pick.corner_radius_mm", "block.specimen_file"};
  const std::string spec_dir = fs::absolute(fs::path(out_dir) / "specimens").string();
  for (const StudyCase& c : s.cases)
    for (int seed = 1; seed <= s.seeds; ++seed) {
      SweepRow row;
      row.name = c.label + "-s" + std::to_string(seed);
      row.scene = fs::absolute(s.scene).lexically_normal().string();
      row.cells = {std::to_string(seed), c.material, fmt(c.corner_radius_mm, 10),
                   spec_dir + "/seed-" + std::to_string(seed) + ".txt"};
      std::vector<std::pair<std::string, std::string>> extra;
      for (const std::string& kv : s.sets) {
        const size_t eq = kv.find('=');
        if (eq == std::string::npos)
          throw std::runtime_error("--set " + kv + ": expected key=value");
        const std::string key = kv.substr(0, eq), value = kv.substr(eq + 1);
        const auto col = std::find(t.columns.begin(), t.columns.end(), key);
        if (col == t.columns.end())
          extra.emplace_back(key, value);
        else
          row.cells[col - t.columns.begin()] = checked_column_set(s, key, value);
      }
      for (size_t k = 0; k < t.columns.size(); ++k)
        row.sets.emplace_back(t.columns[k], row.cells[k]);
      row.sets.insert(row.sets.end(), extra.begin(), extra.end());
      t.rows.push_back(row);
    }
  return t;
}

SweepResult run_study(const StudySpec& s, const SweepTable& t, const SweepOptions& o) {
  std::vector<size_t> first, rest;
  for (size_t r = 0; r < t.rows.size(); ++r) (r < size_t(s.seeds) ? first : rest).push_back(r);
  SweepResult a = run_sweep(t, o, &first);
  if (a.stopped) {
    for (size_t r : rest)  // so that the count of what is finished is true
      if (sweep_row_finished(t.rows[r], o)) a.rows[r].status = RowStatus::kSkipped, ++a.skipped;
    return a;
  }
  const SweepResult b = run_sweep(t, o, &rest);
  for (size_t r : rest) a.rows[r] = b.rows[r];
  a.done += b.done, a.skipped += b.skipped, a.failed += b.failed, a.interrupted += b.interrupted;
  a.stopped = b.stopped;
  a.seconds += b.seconds;
  return a;
}

const std::vector<StudyMetric>& study_metrics() {
  static const std::vector<StudyMetric> m = {
      {"cracks.total", "n (cracks)"},
      {"cracks.tensile", "tensile cracks"},
      {"cracks.shear", "shear cracks"},
      {"cut_area_mm2", "S [mm2]"},
      {"specific_energy.crack_proxy_per_mm2", "n/S [1/mm2]"},
      {kPooledCrackProxy, "sum n / sum S [1/mm2]"},
      {"crushed_area_mm2", "crushed area [mm2]"},
      {"crushing_zone_area_mm2", "crushing zone [mm2]"},
      {"radial_cracks", "radial cracks"},
      {"radial_branches", "radial branches"},
      {"fragments.count", "fragments"},
      {"main_chip_length_mm", "main chip [mm]"},
      {"main_chip_detached_at_mm", "main chip off at [mm]"},
      {"outlined_chip_length_mm", "outlined chip [mm]"},
      {"stages.stage3_main_crack_to_surface", "main crack to surface (share)"},
      {"stages.all_stages", "all stages (share)"},
      {"peak_cutting_force_N", "peak Fc [N/m]"},
      {"mean_cutting_force_N", "mean Fc [N/m]"},
      {"analytical.peak_over_evans_per_m", "peak Fc / Evans"},
      {"material.tn_over_kn_um", "tn/kn [um]"},
      {"material.ts_over_tn", "ts/tn"},
      {"material.kn_over_ks", "kn/ks"},
      {"material.friction", "friction"},
      {"specific_energy.work_MJ_per_m3", "work/volume [MJ/m3]"},
      {"specific_energy.force_over_section_MJ_per_m3", "mean Fc/(h t) [MJ/m3]"},
      {"wall_time_s", "run time [s]"},
  };
  return m;
}

namespace {

MeanSd mean_sd(const std::vector<double>& v) {
  MeanSd r;
  r.n = static_cast<int>(v.size());
  if (v.empty()) return r;
  for (double x : v) r.mean += x;
  r.mean /= v.size();
  if (v.size() > 1) {
    double ss = 0;
    for (double x : v) ss += (x - r.mean) * (x - r.mean);
    r.sd = std::sqrt(ss / (v.size() - 1));
  }
  return r;
}

}  // namespace

MeanSd pooled_ratio(const std::vector<double>& num, const std::vector<double>& den) {
  MeanSd r;
  const size_t n = std::min(num.size(), den.size());
  double sum_num = 0, sum_den = 0;
  for (size_t k = 0; k < n; ++k) sum_num += num[k], sum_den += den[k];
  if (n == 0 || !(sum_den > 0)) return r;
  r.n = static_cast<int>(n);
  r.mean = sum_num / sum_den;
  if (n > 1) {
    double ss = 0;
    for (size_t k = 0; k < n; ++k) ss += (num[k] - r.mean * den[k]) * (num[k] - r.mean * den[k]);
    r.sd = std::sqrt(ss / double(n - 1)) / (sum_den / double(n));
  }
  return r;
}

StudyStats study_stats(const StudySpec& s, const SweepTable& t, const SweepOptions& o) {
  StudyStats st;
  st.spec = s;
  const auto& metrics = study_metrics();
  for (size_t c = 0; c < s.cases.size(); ++c) {
    CaseStats cs;
    cs.c = s.cases[c];
    std::vector<std::vector<double>> vals(metrics.size());
    std::vector<double> cracks, areas;  // per run, paired
    const size_t k_cracks = metric_index("cracks.total"), k_area = metric_index("cut_area_mm2");
    for (int seed = 0; seed < s.seeds; ++seed) {
      const SweepRow& row = t.rows[c * s.seeds + seed];
      const std::string dir = sweep_row_dir(o, row);
      if (seed == 0) cs.seed1_dir = dir;
      nlohmann::json j;
      try {
        j = read_json_file(dir + "/summary.json", "run summary");
      } catch (const InputFileError&) {
        j = nullptr;  // missing or damaged: the run counts as failed
      }
      if (!j.is_object() || j.value("interrupted", false) ||
          j.value("status", std::string("complete")) != "complete") {
        ++st.failed_runs;
        continue;
      }
      ++cs.runs_ok;
      const auto flat = flatten_numeric(j);
      double n = std::nan(""), a = std::nan("");
      for (size_t k = 0; k < metrics.size(); ++k)
        for (const auto& [key, v] : flat)
          if (key == metrics[k].key) {
            vals[k].push_back(v);
            if (k == k_cracks) n = v;
            if (k == k_area) a = v;
          }
      // A run with no chip adds its cracks and no area, as it would to one long cut.
      if (!std::isnan(n) && !std::isnan(a)) cracks.push_back(n), areas.push_back(a);
    }
    for (const auto& v : vals) cs.m.push_back(mean_sd(v)), cs.seeds.push_back({v, {}});
    cs.m[metric_index(kPooledCrackProxy)] = pooled_ratio(cracks, areas);
    cs.seeds[metric_index(kPooledCrackProxy)] = {cracks, areas};
    st.cases.push_back(cs);
  }
  return st;
}

size_t metric_index(const std::string& key) {
  const auto& metrics = study_metrics();
  for (size_t k = 0; k < metrics.size(); ++k)
    if (key == metrics[k].key) return k;
  throw std::runtime_error("study: unknown metric " + key);
}

const MeanSd& stat(const CaseStats& c, const std::string& key) { return c.m.at(metric_index(key)); }

const SeedSample& seed_values(const CaseStats& c, const std::string& key) {
  static const SeedSample none;
  const size_t k = metric_index(key);
  return k < c.seeds.size() ? c.seeds[k] : none;
}

std::string format_g(double v, int prec) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*g", prec, v);
  return b;
}

}  // namespace rockcut
