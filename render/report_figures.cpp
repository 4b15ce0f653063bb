// rockcut: report figures (study panels, specific-energy bars, the accuracy plot).
#include "render/report_figures.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>

#include "render/image.hpp"
#include "render/panel.hpp"
#include "render/plot.hpp"
#include "render/renderer.hpp"
#include "studies/paper_reference.hpp"

namespace rockcut::render {

FrameData frame_from_results(const ResultsFrame& f, const std::vector<std::string>& wall_groups,
                             const std::string& caption) {
  FrameData d;
  const bool have_frag = f.fragment_id.size() == f.x.size();
  for (size_t k = 0; k < f.x.size(); ++k) {
    if (!std::isfinite(f.x[k]) || (have_frag && f.fragment_id[k] == kFragmentRemoved)) continue;
    d.x.push_back(static_cast<float>(f.x[k]));
    d.y.push_back(static_cast<float>(f.y[k]));
    d.r.push_back(static_cast<float>(f.r[k]));
    d.fragment.push_back(have_frag && f.fragment_id[k] >= -1 ? f.fragment_id[k] : 0);
  }
  for (const CrackEvent& c : f.cracks)
    d.cracks.push_back({c.x, c.y, c.angle, c.length, c.type == CrackType::kTensile ? 0 : 1});
  for (const Wall& w : f.walls) {
    WallOutline o;
    o.is_arc = w.shape != WallShape::kSegment;
    o.ax = w.ax, o.ay = w.ay, o.bx = w.bx, o.by = w.by;
    o.cx = w.cx, o.cy = w.cy, o.rho = w.rho, o.a0 = w.a0, o.a1 = w.a1;
    o.group = w.group;
    d.walls.push_back(o);
  }
  d.wall_group_names = wall_groups;
  d.caption = caption;
  return d;
}

FrameData last_frame(const std::string& results_h5, const std::string& caption) {
  ResultsReader r(results_h5);
  if (r.frames() == 0) throw std::runtime_error(results_h5 + ": no frames");
  return frame_from_results(r.frame(r.frames() - 1), r.wall_group_names(), caption);
}

bool draw_study_panel(const StudyStats& s, const std::string& png_path, int columns) {
  std::vector<FrameData> frames;
  std::vector<std::string> titles;
  for (const CaseStats& c : s.cases) {
    const std::string h5 = c.seed1_dir + "/results.h5";
    if (!std::filesystem::exists(h5)) return false;
    const std::string t =
        s.spec.kind == "corner-radius"
            ? "r = " + std::to_string(static_cast<int>(c.c.corner_radius_mm)) + " mm"
            : "rock " + std::to_string(c.c.rock);
    frames.push_back(last_frame(h5, t + ", seed 1, final frame"));
    titles.push_back(t);
  }
  Renderer r;
  RenderOptions o;
  o.width = 900;
  o.height = 620;
  o.mode = ColourMode::kFragment;
  write_png(draw_panels(r, frames, o, columns, titles), png_path);
  return true;
}

void draw_energy_bars(const StudyStats& s, const std::string& png_path) {
  BarSpec b;
  b.title = "Specific energy n/S relative to r = 0 (rock 5, Table 3)";
  b.xlabel = "pick-tip corner radius";
  b.ylabel = "(n/S) / (n/S at r = 0)";
  BarGroup sim{"simulated (mean over seeds)", {}, 0}, pap{"paper, Table 3", {}, 0};
  const double base = stat(s.cases.front(), "specific_energy.crack_proxy_per_mm2").mean;
  for (size_t k = 0; k < s.cases.size() && k < paper::kTable3.size(); ++k) {
    b.categories.push_back(
        "r = " + std::to_string(static_cast<int>(s.cases[k].c.corner_radius_mm)) + " mm");
    const double v = stat(s.cases[k], "specific_energy.crack_proxy_per_mm2").mean;
    sim.values.push_back(base > 0 ? v / base : 0.0);
    pap.values.push_back(paper::kTable3[k].E_over_E0_per_mm2 / paper::kTable3[0].E_over_E0_per_mm2);
  }
  b.groups = {sim, pap};
  write_png(plot_bars(b), png_path);
}

// Largest relative error of each run against its wall time; log10 on both axes
// (the plot API has linear axes only). The references (error 0) are left out.
namespace {

// log10 of the interval of |relative change| behind a point's error: from 0 (-inf, so the
// bar runs to the plot's bottom) when the change's interval holds 0. Both ends y when the
// setting has no interval.
std::pair<double, double> log_error_bar(const AccuracyResult& r, const std::string& key, double y) {
  const auto d = r.diff.find(key);
  if (d == r.diff.end() || !std::isfinite(d->second.rel)) return {y, y};
  const Interval& i = d->second.rel_ci;
  const double hi = std::max(std::abs(i.lo), std::abs(i.hi));
  const double lo = i.contains(0) ? 0 : std::min(std::abs(i.lo), std::abs(i.hi));
  return {lo > 0 ? std::log10(lo) : -HUGE_VAL, std::log10(hi)};
}

}  // namespace

void draw_accuracy_plot(const std::vector<AccuracyResult>& rs, const std::string& png_path) {
  PlotSpec ps;
  ps.title = "rockcut: error against wall time (largest relative error of the group's quantities)";
  ps.xlabel = "log10(wall time [s])";
  ps.ylabel = "log10(relative error)";
  ps.y_from_zero = false;
  std::map<std::string, Series> by_group;
  bool bars = false;
  for (const AccuracyResult& r : rs) {
    if (!r.failure.empty() || r.err.empty()) continue;
    double e = 0;
    std::string key;
    for (const auto& [k, v] : r.err)
      if (v > e) e = v, key = k;
    if (e <= 0 || r.wall_s <= 0) continue;
    Series& s = by_group[r.c.group];
    s.name = r.c.group + " (" + r.c.knob + ")";
    s.markers = true;
    s.x.push_back(std::log10(r.wall_s));
    s.y.push_back(std::log10(e));
    const auto [lo, hi] = log_error_bar(r, key, s.y.back());
    s.y_lo.push_back(lo);
    s.y_hi.push_back(hi);
    bars = bars || lo != hi;
  }
  for (auto& [g, s] : by_group) {
    // Points in wall-time order, so the line runs from cheap to expensive.
    const std::vector<double>& xs = s.x;  // a lambda cannot capture a binding in C++17
    std::vector<size_t> idx(xs.size());
    for (size_t k = 0; k < idx.size(); ++k) idx[k] = k;
    std::sort(idx.begin(), idx.end(), [&xs](size_t a, size_t b) { return xs[a] < xs[b]; });
    Series sorted = s;
    for (size_t k = 0; k < idx.size(); ++k) {
      sorted.x[k] = s.x[idx[k]], sorted.y[k] = s.y[idx[k]];
      sorted.y_lo[k] = s.y_lo[idx[k]], sorted.y_hi[k] = s.y_hi[idx[k]];
    }
    if (!bars) sorted.y_lo.clear(), sorted.y_hi.clear();
    ps.series.push_back(sorted);
  }
  if (bars) ps.ylabel += ", bars: 95 % intervals over the seeds";
  if (ps.series.empty()) return;
  write_png(plot_lines(ps), png_path);
}

}  // namespace rockcut::render
