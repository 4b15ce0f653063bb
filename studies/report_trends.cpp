// rockcut: trend checks of the studies against the paper, and their tables.
// A trend "grows with r" is reproduced when the 95 % bootstrap interval of the r = 0 ->
// r = 3 change lies above 0 and the Spearman rank correlation of the case means with r is
// at least 0.8 (at most one adjacent swap among four radii): the interval answers "is there
// a change, and how large", the ranks "does it run the paper's way in between".
#include "studies/report_trends.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numeric>
#include <sstream>

#include "io/atomic_file.hpp"
#include "studies/paper_reference.hpp"

namespace rockcut {

namespace {

std::string num(double v, int prec = 3) { return format_g(v, prec); }

std::string pm(const MeanSd& s) {
  if (s.n == 0) return "n/a";
  return s.n > 1 ? num(s.mean) + " ± " + num(s.sd, 2) : num(s.mean);
}

std::vector<double> ranks(const std::vector<double>& v) {
  std::vector<size_t> idx(v.size());
  std::iota(idx.begin(), idx.end(), 0);
  std::sort(idx.begin(), idx.end(), [&](size_t a, size_t b) { return v[a] < v[b]; });
  std::vector<double> r(v.size());
  for (size_t k = 0; k < idx.size();) {
    size_t e = k;
    while (e + 1 < idx.size() && v[idx[e + 1]] == v[idx[k]]) ++e;
    for (size_t q = k; q <= e; ++q) r[idx[q]] = 0.5 * double(k + e);  // ties share the mean rank
    k = e + 1;
  }
  return r;
}

double spearman(const std::vector<double>& x, const std::vector<double>& y) {
  const auto rx = ranks(x), ry = ranks(y);
  const double mx = std::accumulate(rx.begin(), rx.end(), 0.0) / rx.size();
  const double my = std::accumulate(ry.begin(), ry.end(), 0.0) / ry.size();
  double sxy = 0, sxx = 0, syy = 0;
  for (size_t k = 0; k < rx.size(); ++k) {
    sxy += (rx[k] - mx) * (ry[k] - my);
    sxx += (rx[k] - mx) * (rx[k] - mx);
    syy += (ry[k] - my) * (ry[k] - my);
  }
  return sxx > 0 && syy > 0 ? sxy / std::sqrt(sxx * syy) : 0.0;
}

double se(const MeanSd& s) { return s.n > 1 ? s.sd / std::sqrt(double(s.n)) : 0.0; }

std::string signed_num(double v, int prec = 3) {
  if (!std::isfinite(v)) return "n/a";
  return (v > 0 ? "+" : "") + num(v, prec);
}

std::string interval(const Interval& i, double scale = 1, int prec = 2) {
  if (!std::isfinite(i.lo) || !std::isfinite(i.hi)) return "n/a";
  return "[" + signed_num(scale * i.lo, prec) + ", " + signed_num(scale * i.hi, prec) + "]";
}

std::string seeds_needed(const Effect& e) {
  if (std::isnan(e.seeds_needed)) return "n/a";
  return std::isinf(e.seeds_needed) ? "∞" : num(e.seeds_needed, 6);
}

// The bootstrap part of a check: the effect, its direction against the paper's.
void bootstrap(TrendCheck& t, const StudyStats& s, const SeedGroup& ref, const SeedGroup& other,
               const BootstrapOptions& o) {
  t.effect = compare_groups(ref, other, o);
  t.seeds = s.spec.seeds;
  const Verdict want = t.expected > 0 ? Verdict::kGrows : Verdict::kFalls;
  t.reproduced = t.effect.verdict == want && t.rank_ok;
}

// sign = +1: grows with r; -1: shrinks. The effect is r = 0 -> r = 3; beside it the rank
// check of the four case means, which the interval of the ends cannot see.
TrendCheck monotone(const StudyStats& s, const std::string& key, const std::string& statement,
                    int sign, const BootstrapOptions& o) {
  TrendCheck t;
  t.statement = statement;
  t.key = key;
  t.expected = sign;
  std::vector<double> r, m;
  std::string vals;
  for (const CaseStats& c : s.cases) {
    const MeanSd& v = stat(c, key);
    r.push_back(c.c.corner_radius_mm);
    m.push_back(sign * v.mean);
    vals += (vals.empty() ? "" : ", ") + ("r=" + num(c.c.corner_radius_mm) + ": " + pm(v));
  }
  const CaseStats& first = s.cases.front();
  const CaseStats& last = s.cases.back();
  const double rho = spearman(r, m);
  t.rank_ok = rho >= 0.8;
  t.rank =
      "Spearman rho = " + num(sign * rho, 2) + " (needs " + (sign > 0 ? ">= 0.8" : "<= -0.8") + ")";
  t.contrast = "r=" + num(first.c.corner_radius_mm) + " -> r=" + num(last.c.corner_radius_mm);
  bootstrap(t, s, {seed_values(first, key)}, {seed_values(last, key)}, o);
  const MeanSd& a = stat(first, key);
  const MeanSd& b = stat(last, key);
  t.evidence = key + ": " + vals + "; before the intervals: end-to-end change " +
               num(b.mean - a.mean) + " against standard errors " + num(se(a) + se(b), 2);
  return t;
}

// The seeds of a key for the rocks in [lo, hi], one sample per rock.
SeedGroup rocks(const StudyStats& s, const std::string& key, int lo, int hi) {
  SeedGroup g;
  for (const CaseStats& c : s.cases)
    if (c.c.rock >= lo && c.c.rock <= hi && stat(c, key).n > 0) g.push_back(seed_values(c, key));
  return g;
}

// The soft rocks' mean (over rocks 1-2 of each rock's mean) against the harder rocks'
// (3-5): reproduced when the interval of soft - hard excludes 0 on the paper's side.
TrendCheck soft_vs_hard(const StudyStats& s, const std::string& key, const std::string& statement,
                        bool soft_larger, const BootstrapOptions& o) {
  TrendCheck t;
  t.statement = statement;
  t.key = key;
  t.expected = soft_larger ? +1 : -1;
  t.contrast = "hard (rocks 3-5) -> soft (rocks 1-2)";
  bootstrap(t, s, rocks(s, key, 3, 5), rocks(s, key, 1, 2), o);
  std::string per;
  for (const CaseStats& c : s.cases)
    per +=
        (per.empty() ? "" : ", ") + ("rock " + std::to_string(c.c.rock) + ": " + pm(stat(c, key)));
  t.evidence = key + ": soft (rocks 1-2) mean " + num(t.effect.other) + " vs medium-hard/hard " +
               "(3-5) mean " + num(t.effect.ref) + " (" + per + ")";
  return t;
}

}  // namespace

std::vector<TrendCheck> corner_radius_trends(const StudyStats& s, const BootstrapOptions& o) {
  return {monotone(s, "crushing_zone_area_mm2", paper::kTrendCrushingGrowsWithR, +1, o),
          monotone(s, "radial_cracks", paper::kTrendRadialGrowsWithR, +1, o),
          monotone(s, "radial_branches",
                   std::string(paper::kTrendRadialGrowsWithR) +
                       " (branches beyond the ring next to the zone)",
                   +1, o),
          monotone(s, "fragments.count", paper::kTrendFragmentsGrowWithR, +1, o),
          monotone(s, "main_chip_length_mm", paper::kTrendChipShrinksWithR, -1, o),
          monotone(s, "outlined_chip_length_mm",
                   std::string(paper::kTrendChipShrinksWithR) + " (chip outlined by the cracks)",
                   -1, o),
          monotone(s, "specific_energy.crack_proxy_per_mm2", paper::kTrendEnergyGrowsWithR, +1, o),
          monotone(s, kPooledCrackProxy,
                   std::string(paper::kTrendEnergyGrowsWithR) +
                       " (pooled over the seeds: sum n / sum S)",
                   +1, o)};
}

std::vector<TrendCheck> rock_strength_trends(const StudyStats& s, const BootstrapOptions& o) {
  return {soft_vs_hard(s, "cracks.total", paper::kTrendSoftLessDamage, false, o),
          soft_vs_hard(s, "crushing_zone_area_mm2", paper::kTrendSoftLargerCrushing, true, o)};
}

nlohmann::json trend_json(const TrendCheck& t) {
  const Effect& e = t.effect;
  auto finite = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); };
  return {{"statement", t.statement},
          {"reproduced", t.reproduced},
          {"evidence", t.evidence},
          {"metric", t.key},
          {"contrast", t.contrast},
          {"paper_direction", t.expected > 0 ? "grows" : "falls"},
          {"effect",
           {{"reference", finite(e.ref)},
            {"other", finite(e.other)},
            {"diff", finite(e.diff)},
            {"diff_ci95", {finite(e.diff_ci.lo), finite(e.diff_ci.hi)}},
            {"relative", finite(e.rel)},
            {"relative_ci95", {finite(e.rel_ci.lo), finite(e.rel_ci.hi)}},
            {"resamples", e.resamples}}},
          {"seeds_run_per_case", t.seeds},
          {"seeds_with_value", {e.n_ref, e.n_other}},
          {"sigma_per_seed", finite(e.sigma_pooled)},
          {"seeds_needed_80pct_power", finite(e.seeds_needed)},  // null: infinite or unknown
          {"verdict", verdict_text(e)},
          {"rank_check", t.rank.empty() ? nlohmann::json() : nlohmann::json(t.rank)},
          {"rank_check_passes", t.rank_ok}};
}

std::string trends_markdown(const std::vector<TrendCheck>& trends) {
  std::ostringstream o;
  o << "Effect: the change between the two groups named, with its 95 % percentile bootstrap "
       "interval over the seeds (seeds redrawn within each case, a pooled ratio pooled again); "
       "seeds: run per case / needed per case to detect the observed change with 80 % power at "
       "alpha 0.05; reproduced: the interval excludes 0 on the paper's side"
    << (trends.empty() || trends.front().rank.empty() ? "" : " and the rank check passes")
    << ".\n\n"
    << "| paper's trend | result | effect | change (95 % CI) | relative (95 % CI) | seeds run / "
       "needed | verdict | rank check | numbers |\n|---|---|---|---|---|---|---|---|---|\n";
  for (const TrendCheck& t : trends) {
    const Effect& e = t.effect;
    o << "| " << t.statement << " | **" << (t.reproduced ? "reproduced" : "not reproduced")
      << "** | " << t.contrast << " | " << signed_num(e.diff) << " " << interval(e.diff_ci) << " | "
      << signed_num(100 * e.rel) << " % " << interval(e.rel_ci, 100, 3) << " % | " << t.seeds
      << " / " << seeds_needed(e) << " | " << verdict_text(e)
      << " (paper: " << (t.expected > 0 ? "grows" : "falls") << ") | "
      << (t.rank.empty() ? "-" : t.rank + (t.rank_ok ? ": passes" : ": fails")) << " | "
      << t.evidence << " |\n";
  }
  return o.str();
}

// Rocks equal in their dimensionless micro groups (on one packing) are scaled copies: at
// quasi-static speed they cut alike, forces in proportion to kn
// (tests/system/test_cut_similarity.cpp). Naming them tells the reader which differences between
// rocks the strength cannot explain.
std::string similar_rocks_note(const StudyStats& s) {
  const double tol = 0.05;
  auto close = [tol](double a, double b) {
    return a == b || std::abs(a - b) <= tol * std::max(std::abs(a), std::abs(b));
  };
  auto alike = [&](const CaseStats& ca, const CaseStats& cb) {
    for (const char* k : {"material.tn_over_kn_um", "material.ts_over_tn", "material.kn_over_ks",
                          "material.friction"})
      if (stat(ca, k).n == 0 || stat(cb, k).n == 0 || !close(stat(ca, k).mean, stat(cb, k).mean))
        return false;
    return true;
  };
  std::vector<int> group(s.cases.size(), -1);
  std::ostringstream o;
  for (size_t a = 0; a < s.cases.size(); ++a) {
    if (group[a] >= 0) continue;
    std::string members = s.cases[a].c.label;
    int n = 1;
    for (size_t b = a + 1; b < s.cases.size(); ++b) {
      if (group[b] < 0 && alike(s.cases[a], s.cases[b]))
        group[b] = int(a), members += ", " + s.cases[b].c.label, ++n;
    }
    if (n > 1) o << (o.tellp() > 0 ? "; " : "") << members;
  }
  if (o.tellp() == 0) return "";
  return "Similar rocks (tn/kn, ts/tn, kn/ks and friction within 5 %): " + o.str() +
         ". At quasi-static speed such rocks are scaled copies of one another (same cracks, forces "
         "in "
         "proportion to kn), so differences between them are scatter or rate effects, not "
         "strength.\n\n";
}

// Beside the paper's Table 3: n, S and n/S, as the mean of the cuts' ratios and pooled.
static std::string table3_markdown(const StudyStats& s) {
  std::ostringstream o;
  o << "| r [mm] | n sim | n paper | S sim [mm²] | S paper [mm²] | n/S sim | E/E0 paper | n/S ÷ "
       "(n/S at r=0) sim | "
       "paper | Σn/ΣS sim | Σn/ΣS ÷ (at r=0) |\n|---|---|---|---|---|---|---|---|---|---|---|\n";
  const double base = stat(s.cases.front(), "specific_energy.crack_proxy_per_mm2").mean;
  const double pooled_base = stat(s.cases.front(), kPooledCrackProxy).mean;
  for (size_t k = 0; k < s.cases.size() && k < paper::kTable3.size(); ++k) {
    const auto& p = paper::kTable3[k];
    const CaseStats& c = s.cases[k];
    const MeanSd& e = stat(c, "specific_energy.crack_proxy_per_mm2");
    const MeanSd& q = stat(c, kPooledCrackProxy);
    o << "| " << num(c.c.corner_radius_mm) << " | " << pm(stat(c, "cracks.total")) << " | "
      << p.n_microcracks << " | " << pm(stat(c, "cut_area_mm2")) << " | " << p.cut_area_mm2 << " | "
      << pm(e) << " | " << p.E_over_E0_per_mm2 << " | " << (base > 0 ? num(e.mean / base) : "n/a")
      << " | " << num(p.E_over_E0_per_mm2 / paper::kTable3[0].E_over_E0_per_mm2) << " | " << pm(q)
      << " | " << (pooled_base > 0 && q.n > 0 ? num(q.mean / pooled_base) : "n/a") << " |\n";
  }
  return o.str() + "\n";
}

std::string study_markdown(const StudyStats& s, const std::vector<TrendCheck>& trends) {
  std::ostringstream o;
  const auto& metrics = study_metrics();
  o << "Ensemble of " << s.spec.seeds << " seed(s) per case (mean ± sample standard deviation)"
    << (s.spec.quick ? "; QUICK settings (smaller block, shallower cut, 1 mm penetration)" : "")
    << ".";
  // The seeds asked for are not the seeds behind a case's numbers when runs failed.
  if (s.failed_runs > 0) {
    o << " " << s.failed_runs << " run(s) failed and are left out, so the cases hold";
    for (size_t k = 0; k < s.cases.size(); ++k)
      o << (k ? ", " : " ") << s.cases[k].c.label << " " << s.cases[k].runs_ok;
    o << " of " << s.spec.seeds << " seeds.";
  }
  o << "\n\n";
  if (s.spec.kind == "corner-radius") o << table3_markdown(s);
  o << "| case |";
  for (const auto& m : metrics) o << " " << m.label << " |";
  o << "\n|---|";
  for (size_t k = 0; k < metrics.size(); ++k) o << "---|";
  o << "\n";
  for (const CaseStats& c : s.cases) {
    o << "| " << c.c.label << " |";
    for (const MeanSd& v : c.m) o << " " << pm(v) << " |";
    o << "\n";
  }
  o << "\n";
  if (s.spec.kind == "rock-strength") o << similar_rocks_note(s);
  o << trends_markdown(trends);
  return o.str();
}

void write_study_tables(const StudyStats& s, const std::vector<TrendCheck>& trends,
                        const std::string& dir) {
  const auto& metrics = study_metrics();
  std::ostringstream csv;
  csv.precision(10);
  csv << "case,corner_radius_mm,rock,material,seeds_ok";
  for (const auto& m : metrics) csv << "," << m.key << ".mean," << m.key << ".sd";
  csv << "\n";
  nlohmann::json j;
  j["study"] = s.spec.kind;
  j["seeds"] = s.spec.seeds;
  j["quick"] = s.spec.quick;
  j["sets"] = s.spec.sets;
  j["failed_runs"] = s.failed_runs;
  for (const CaseStats& c : s.cases) {
    csv << c.c.label << "," << c.c.corner_radius_mm << "," << c.c.rock << "," << c.c.material << ","
        << c.runs_ok;
    nlohmann::json cj = {{"case", c.c.label},        {"corner_radius_mm", c.c.corner_radius_mm},
                         {"rock", c.c.rock},         {"material", c.c.material},
                         {"seed1_dir", c.seed1_dir}, {"seeds_ok", c.runs_ok}};
    for (size_t k = 0; k < metrics.size(); ++k) {
      csv << "," << c.m[k].mean << "," << c.m[k].sd;
      nlohmann::json& mj = cj["metrics"][metrics[k].key];
      mj = {{"mean", c.m[k].mean}, {"sd", c.m[k].sd}, {"n", c.m[k].n}};
      // The seeds' own values, for intervals of other statistics than the report's.
      if (k < c.seeds.size()) {
        mj["per_seed"] = c.seeds[k].num;
        if (c.seeds[k].pooled()) mj["per_seed_den"] = c.seeds[k].den;
      }
    }
    csv << "\n";
    j["cases"].push_back(cj);
  }
  for (const TrendCheck& t : trends) j["trends"].push_back(trend_json(t));
  std::filesystem::create_directories(dir);
  write_file_atomic(dir + "/table.csv", csv.str());
  write_file_atomic(dir + "/table.json", j.dump(2) + "\n");
  write_file_atomic(dir + "/table.md", study_markdown(s, trends));
}

}  // namespace rockcut
