// rockcut: the stages of a cut (see cut_stages.hpp; definitions in docs/dev/model.md).
#include "analysis/cut_stages.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>

#include "analysis/outlined_chip.hpp"

namespace rockcut {

// The tie is read along bonds, broken or not (the bond list keeps them), so it holds
// after the chip has lifted off the zone and through the broken pieces that often lie
// between the chip and the zone along the rake face; the body does not conduct it.
std::vector<char> fragments_tied_to_zone(const BondState& bonds, const FragmentResult& o,
                                         const std::vector<uint8_t>& in_zone) {
  const size_t n = o.id.size();
  if (in_zone.size() != n)
    throw std::runtime_error("fragments_tied_to_zone: " + std::to_string(in_zone.size()) +
                             " zone flags for " + std::to_string(n) + " discs");
  std::vector<uint32_t> parent(n);
  for (uint32_t i = 0; i < n; ++i) parent[i] = i;
  auto find = [&](uint32_t a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  };
  for (size_t b = 0; b < bonds.size(); ++b) {
    const uint32_t i = bonds.i[b], j = bonds.j[b];
    if (o.id[i] == kRockBody || o.id[j] == kRockBody) continue;
    const uint32_t ri = find(i), rj = find(j);
    if (ri != rj) parent[std::max(ri, rj)] = std::min(ri, rj);
  }
  std::vector<char> tied(n, 0);
  for (uint32_t i = 0; i < n; ++i)
    if (in_zone[i] && o.id[i] != kRockBody) tied[find(i)] = 1;
  std::vector<char> at(o.fragments.size() + 1, 0);
  for (uint32_t i = 0; i < n; ++i)
    if (o.id[i] >= 1 && tied[find(i)]) at[o.id[i]] = 1;
  return at;
}

namespace {

// Mean F_c over the history samples with lo < penetration <= hi; NaN if none.
double mean_force(const ForceHistory& f, double lo, double hi) {
  double s = 0;
  int n = 0;
  for (size_t k = 0; k < f.fc.size(); ++k)
    if (f.penetration[k] > lo && f.penetration[k] <= hi) s += f.fc[k], ++n;
  return n ? s / n : std::numeric_limits<double>::quiet_NaN();
}

nlohmann::json num(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

}  // namespace

StageSample sample_stages(const ParticleState& p, const BondState& bonds,
                          const std::vector<CrackEvent>& cracks, const FragmentResult& frags,
                          const std::vector<uint32_t>& initial_bonds,
                          const std::vector<uint8_t>& boundary, PickPoint tip, double penetration,
                          std::vector<uint8_t>& zone_so_far) {
  StageSample s;
  s.penetration = penetration;
  const CutAnalysis a = analyse_cut(p, bonds, cracks, frags, initial_bonds, tip, ForceHistory{});
  s.zone_discs = a.zone_discs;
  s.zone_area = a.zone_area;
  s.radial_cracks = a.radial_cracks;
  zone_so_far.resize(p.size(), 0);
  bool any = false;
  for (size_t i = 0; i < p.size(); ++i) {
    zone_so_far[i] |= a.in_zone[i];
    any = any || zone_so_far[i];
  }
  if (!any) return s;
  const FragmentResult o =
      outlined_fragments(p, bonds, cracks, boundary, initial_bonds, 0.5 * a.link_distance,
                         std::numeric_limits<double>::infinity());
  const std::vector<char> at_zone = fragments_tied_to_zone(bonds, o, zone_so_far);
  std::vector<char> at_top(o.fragments.size() + 1, 0);
  const double top = -0.5 * mean_diameter(p);
  for (uint32_t i = 0; i < p.size(); ++i)
    if (o.id[i] >= 1 && p.y[i] + p.r[i] >= top) at_top[o.id[i]] = 1;
  for (size_t k = 1; k <= o.fragments.size(); ++k) {
    if (!at_zone[k] || !at_top[k]) continue;
    s.chip_length = o.fragments[k - 1].feret;  // fragments come largest first
    s.chip_area = o.fragments[k - 1].area;
    break;
  }
  return s;
}

std::vector<double> stage_row(const StageSample& s) {
  return {s.penetration * 1e3,     double(s.zone_discs), s.zone_area * 1e6,
          double(s.radial_cracks), s.chip_length * 1e3,  s.chip_area * 1e6};
}

std::vector<std::string> stage_row_names() {
  return {"penetration_mm", "crushing_zone_discs",    "crushing_zone_area_mm2",
          "radial_cracks",  "surface_chip_length_mm", "surface_chip_area_mm2"};
}

namespace {

// Stage 1: where the first cracks of the cut lie, against the tip at their time; true if
// most lie ahead of it. Writes the first_* keys.
bool first_cracks_ahead(const std::vector<CrackEvent>& cracks, PickPoint tip_end, double pen_end,
                        double near, int first, nlohmann::json& j) {
  int seen = 0, ahead = 0;
  std::vector<double> dist;
  for (const CrackEvent& c : cracks) {
    if (seen == first) break;
    const double tx = tip_end.x - (pen_end - c.penetration);
    ++seen;
    dist.push_back(std::hypot(c.x - tx, c.y - tip_end.y));
    ahead += c.x > tx && dist.back() <= near;
  }
  std::sort(dist.begin(), dist.end());
  j["first_crack_mm"] =
      cracks.empty() ? nlohmann::json() : nlohmann::json(cracks.front().penetration * 1e3);
  j["first_cracks_looked_at"] = seen;
  j["first_cracks_ahead_of_tip"] = ahead;
  j["first_cracks_median_distance_mm"] =
      dist.empty() ? nlohmann::json() : nlohmann::json(dist[dist.size() / 2] * 1e3);
  return seen > 0 && 2 * ahead > seen;
}

}  // namespace

nlohmann::json stages_summary(const std::vector<std::vector<double>>& rows,
                              const std::vector<CrackEvent>& cracks, const ForceHistory& force,
                              PickPoint tip_end, double pen_end, const StageParams& sp) {
  using nlohmann::json;
  const double near = sp.near_tip > 0 ? sp.near_tip : 0.5 * std::fabs(tip_end.y);
  json j;
  const bool s1 = first_cracks_ahead(cracks, tip_end, pen_end, near, sp.first_cracks, j);
  // Stages 2 and 3: the first fragment check at which each held (columns as stage_row).
  enum { kPen = 0, kZoneDiscs = 1, kRadial = 3, kChip = 4 };
  double p2 = -1, p3 = -1, chip = 0;
  for (const auto& r : rows) {
    if (p2 < 0 && r[kZoneDiscs] > 0 && r[kRadial] >= 1) p2 = r[kPen];
    if (p3 < 0 && r[kChip] > 0) p3 = r[kPen];
  }
  if (!rows.empty()) chip = rows.back()[kChip];
  j["zone_with_radial_crack_mm"] = p2 < 0 ? json() : json(p2);
  j["main_crack_to_surface_mm"] = p3 < 0 ? json() : json(p3);
  j["surface_chip_length_mm_at_end"] = chip;
  bool drops = false;
  if (p3 >= 0) {
    const double w = sp.force_window, q = p3 * 1e-3;
    const double before = mean_force(force, q - w, q), after = mean_force(force, q, q + w);
    j["force_before_chip_N"] = num(before);
    j["force_after_chip_N"] = num(after);
    drops = std::isfinite(before) && std::isfinite(after) && after < before;
  }
  j["stage1_first_cracks_at_tip"] = s1;
  j["stage2_crushing_zone_radial_cracks"] = p2 >= 0;
  j["stage3_main_crack_to_surface"] = p3 >= 0;
  j["force_drops_at_chip"] = drops;
  j["all_stages"] = s1 && p2 >= 0 && p3 >= 0 && drops;
  j["definitions"] = {
      {"near_tip_mm", near * 1e3},
      {"force_window_mm", sp.force_window * 1e3},
      {"stage1",
       "most of the first " + std::to_string(sp.first_cracks) +
           " cracks lie ahead of the pick's tip point at their time: in front of it in the cutting "
           "direction and within near_tip_mm (half the cut depth) of it"},
      {"stage2", "a fragment check finds a crushing zone with at least one radial crack"},
      {"stage3",
       "a fragment check finds an outlined fragment that reaches the top surface and is tied "
       "to the crushing zone through material cut off from the rock body (joined along every "
       "bond, broken or not): the main crack has run from the zone to the "
       "free surface and outlines the chip (surface_chip_length_mm in chip_history.csv)"},
      {"force_drops_at_chip",
       "mean F_c over force_window_mm after stage 3 is below the mean over "
       "the window before it"}};
  return j;
}

std::string stages_line(const nlohmann::json& j, double pen_end) {
  auto at = [&](const char* key) { return j[key].is_null() ? -1.0 : j[key].get<double>(); };
  const double p2 = at("zone_with_radial_crack_mm"), p3 = at("main_crack_to_surface_mm");
  char s2[64], s3[256], buf[640];
  if (p2 < 0)
    std::snprintf(s2, sizeof s2, "no");
  else
    std::snprintf(s2, sizeof s2, "at %.2f mm", p2);
  if (p3 < 0)
    std::snprintf(s3, sizeof s3, "not by %.2f mm", pen_end * 1e3);
  else
    std::snprintf(
        s3, sizeof s3, "at %.2f mm (chip %.1f mm long at the end); F_c %s, %.0f -> %.0f kN/m", p3,
        j["surface_chip_length_mm_at_end"].get<double>(),
        j["force_drops_at_chip"].get<bool>() ? "falls" : "does not fall",
        j.value("force_before_chip_N", 0.0) * 1e-3, j.value("force_after_chip_N", 0.0) * 1e-3);
  std::snprintf(
      buf, sizeof buf,
      "stages: (1) first cracks ahead of the tip: %s (%d of the first %d); (2) crushing zone "
      "with a radial crack: %s; (3) main crack from the zone to the free surface: %s",
      j["stage1_first_cracks_at_tip"].get<bool>() ? "yes" : "no",
      j["first_cracks_ahead_of_tip"].get<int>(), j["first_cracks_looked_at"].get<int>(), s2, s3);
  return buf;
}

}  // namespace rockcut
