// rockcut: analysis of a finished cut. Definitions (and why) in docs/dev/model.md.
#include "analysis/cut_analysis.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

#include "analysis/outlined_chip.hpp"

namespace rockcut {
namespace {

constexpr double kPi = 3.14159265358979323846;

[[noreturn]] void fail(const std::string& what) {
  throw std::runtime_error("analyse_cut: " + what);
}

// Smallest-index-root union-find (deterministic labels whatever the pair order).
struct Sets {
  std::vector<uint32_t> parent;
  explicit Sets(size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0u); }
  uint32_t find(uint32_t a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  }
  void unite(uint32_t a, uint32_t b) {
    a = find(a), b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
};

// Calls f(a, b), a < b, for every pair of points closer than `cell` (and some
// farther ones: f must test the distance itself). Uniform grid of that cell size.
template <class F>
void for_near_pairs(const std::vector<double>& x, const std::vector<double>& y, double cell,
                    F&& f) {
  std::unordered_map<uint64_t, std::vector<uint32_t>> grid;
  auto key = [](int64_t ix, int64_t iy) {
    return (static_cast<uint64_t>(ix) << 32) ^ (static_cast<uint64_t>(iy) & 0xffffffffULL);
  };
  std::vector<int64_t> cx(x.size()), cy(x.size());
  for (uint32_t i = 0; i < x.size(); ++i) {
    cx[i] = static_cast<int64_t>(std::floor(x[i] / cell));
    cy[i] = static_cast<int64_t>(std::floor(y[i] / cell));
    grid[key(cx[i], cy[i])].push_back(i);
  }
  for (uint32_t a = 0; a < x.size(); ++a)
    for (int64_t dx = -1; dx <= 1; ++dx)
      for (int64_t dy = -1; dy <= 1; ++dy) {
        auto it = grid.find(key(cx[a] + dx, cy[a] + dy));
        if (it == grid.end()) continue;
        for (uint32_t b : it->second)
          if (b > a) f(a, b);
      }
}

void check(const ParticleState& p, const BondState& bonds, const std::vector<CrackEvent>& cracks,
           const FragmentResult& frags, const std::vector<uint32_t>& initial_bonds,
           const CutAnalysisParams& cp) {
  const size_t n = p.size();
  if (initial_bonds.size() != n)
    fail("initial_bonds has " + std::to_string(initial_bonds.size()) + " entries for " +
         std::to_string(n) + " discs");
  if (frags.id.size() != n)
    fail("fragment result labels " + std::to_string(frags.id.size()) + " discs, state has " +
         std::to_string(n));
  if (bonds.intact.size() != bonds.size()) fail("bond arrays i and intact differ in size");
  for (size_t k = 0; k < cracks.size(); ++k)
    if (cracks[k].i >= n || cracks[k].j >= n)
      fail("crack " + std::to_string(k) + " names disc " +
           std::to_string(std::max(cracks[k].i, cracks[k].j)) + ", but the state has " +
           std::to_string(n) + " discs");
  auto bad = [](const char* key, double v, const char* why) {
    std::ostringstream s;
    s << key << " = " << v << " " << why;
    fail(s.str());
  };
  if (!(cp.damage_fraction > 0.0 && cp.damage_fraction <= 1.0))
    bad("damage_fraction", cp.damage_fraction, "is outside (0, 1]");
  if (!(cp.porosity >= 0.0 && cp.porosity < 1.0)) bad("porosity", cp.porosity, "is outside [0, 1)");
  if (!(cp.cut_depth > 0.0)) bad("cut_depth", cp.cut_depth, "m must be > 0");
  if (!(cp.thickness > 0.0)) bad("thickness", cp.thickness, "m must be > 0");
  for (double v : {cp.seed_distance, cp.touch_tolerance, cp.link_distance, cp.radial_min_length})
    if (!(v >= 0.0)) bad("a length parameter", v, "m must be >= 0 (0 selects the default)");
}

// Crushing zone: damaged discs (lost >= damage_fraction of their initial bonds),
// the touching clusters of them that come within seed_distance of the tip.
void find_zone(const ParticleState& p, const BondState& bonds,
               const std::vector<uint32_t>& initial_bonds, PickPoint tip,
               const CutAnalysisParams& cp, CutAnalysis& a) {
  const size_t n = p.size();
  const std::vector<uint32_t> now = bonds_per_disc(bonds, n, true);
  std::vector<uint32_t> dmg;
  std::vector<double> dx, dy;
  double rmax = 0;
  for (uint32_t i = 0; i < n; ++i) {
    if (initial_bonds[i] == 0) continue;
    const double lost = 1.0 - static_cast<double>(now[i]) / static_cast<double>(initial_bonds[i]);
    if (lost + 1e-12 < cp.damage_fraction) continue;
    dmg.push_back(i), dx.push_back(p.x[i]), dy.push_back(p.y[i]);
    rmax = std::max(rmax, p.r[i]);
  }
  a.in_zone.assign(n, 0);
  if (dmg.empty()) return;
  Sets sets(dmg.size());
  for_near_pairs(dx, dy, 2.0 * rmax + a.touch_tolerance, [&](uint32_t u, uint32_t v) {
    const uint32_t i = dmg[u], j = dmg[v];
    if (std::hypot(p.x[i] - p.x[j], p.y[i] - p.y[j]) <= p.r[i] + p.r[j] + a.touch_tolerance)
      sets.unite(u, v);
  });
  std::vector<char> seeded(dmg.size(), 0);
  for (uint32_t u = 0; u < dmg.size(); ++u) {
    const uint32_t i = dmg[u];
    if (std::hypot(p.x[i] - tip.x, p.y[i] - tip.y) - p.r[i] <= a.seed_distance)
      seeded[sets.find(u)] = 1;
  }
  std::vector<double> zx, zy;
  double rsum = 0;
  for (uint32_t u = 0; u < dmg.size(); ++u) {
    if (!seeded[sets.find(u)]) continue;
    const uint32_t i = dmg[u];
    a.in_zone[i] = 1;
    ++a.zone_discs;
    a.zone_area += kPi * p.r[i] * p.r[i];
    rsum += p.r[i];
    zx.push_back(p.x[i]), zy.push_back(p.y[i]);
  }
  if (a.zone_discs == 0) return;
  // Steiner: area of (hull of centres) + disc of radius rbar = A + P rbar + pi rbar^2.
  const double rbar = rsum / a.zone_discs;
  const std::vector<uint32_t> hull = convex_hull(zx, zy);
  const double ah = hull.size() >= 3 ? polygon_area(zx, zy, hull) : 0.0;
  a.zone_hull_area = ah + polygon_perimeter(zx, zy, hull) * rbar + kPi * rbar * rbar;
}

// Branches of the radial chains: their cracks farther than `link` from the zone, linked
// again among themselves, that reach `reach` beyond it. A ring of cracks hugging the zone
// joins the cracks that leave it into one chain; without the ring's cracks each is a branch.
int count_branches(const std::vector<double>& cx, const std::vector<double>& cy,
                   const std::vector<double>& dist, Sets& chains, const std::vector<char>& radial,
                   double link, double reach) {
  std::vector<double> bx, by, bd;
  for (uint32_t u = 0; u < cx.size(); ++u)
    if (radial[chains.find(u)] && dist[u] > link)
      bx.push_back(cx[u]), by.push_back(cy[u]), bd.push_back(dist[u]);
  Sets sets(bx.size());
  for_near_pairs(bx, by, link, [&](uint32_t u, uint32_t v) {
    if (std::hypot(bx[u] - bx[v], by[u] - by[v]) <= link) sets.unite(u, v);
  });
  std::vector<double> far(bx.size(), -std::numeric_limits<double>::infinity());
  for (uint32_t u = 0; u < bx.size(); ++u) far[sets.find(u)] = std::max(far[sets.find(u)], bd[u]);
  int n = 0;
  for (uint32_t u = 0; u < bx.size(); ++u) n += sets.find(u) == u && far[u] >= reach;
  return n;
}

// Radial cracks: chains (link_distance apart) of the cracks outside the zone that
// start within link_distance of a zone disc and reach radial_min_length beyond it.
void find_radial(const ParticleState& p, const std::vector<CrackEvent>& cracks,
                 const CutAnalysisParams& cp, CutAnalysis& a) {
  if (a.zone_discs == 0) return;  // no zone: nothing to radiate from
  std::vector<uint32_t> zone;
  for (uint32_t i = 0; i < p.size(); ++i)
    if (a.in_zone[i]) zone.push_back(i);
  std::vector<double> cx, cy, dist;
  for (const CrackEvent& c : cracks) {
    if (c.penetration > cp.max_penetration || a.in_zone[c.i] || a.in_zone[c.j]) continue;
    double x = c.x, y = c.y;
    if (cp.final_crack_positions) {
      const double s = p.r[c.i] / (p.r[c.i] + p.r[c.j]);
      x = p.x[c.i] + s * (p.x[c.j] - p.x[c.i]);
      y = p.y[c.i] + s * (p.y[c.j] - p.y[c.i]);
    }
    double d = std::numeric_limits<double>::infinity();
    for (uint32_t k : zone) d = std::min(d, std::hypot(x - p.x[k], y - p.y[k]) - p.r[k]);
    cx.push_back(x), cy.push_back(y), dist.push_back(d);
  }
  if (cx.empty()) return;
  Sets sets(cx.size());
  const double link = a.link_distance;
  for_near_pairs(cx, cy, link, [&](uint32_t u, uint32_t v) {
    if (std::hypot(cx[u] - cx[v], cy[u] - cy[v]) <= link) sets.unite(u, v);
  });
  std::vector<double> dmin(cx.size(), std::numeric_limits<double>::infinity());
  std::vector<double> dmax(cx.size(), -std::numeric_limits<double>::infinity());
  for (uint32_t u = 0; u < cx.size(); ++u) {
    const uint32_t root = sets.find(u);
    dmin[root] = std::min(dmin[root], dist[u]);
    dmax[root] = std::max(dmax[root], dist[u]);
  }
  std::vector<char> radial(cx.size(), 0);
  for (uint32_t u = 0; u < cx.size(); ++u) {
    if (sets.find(u) != u) continue;
    ++a.crack_chains;
    if (dmin[u] <= link && dmax[u] >= a.radial_min_length) ++a.radial_cracks, radial[u] = 1;
  }
  a.radial_branches = count_branches(cx, cy, dist, sets, radial, link, a.radial_min_length);
}

// The outlined chip (outlined_chip.hpp). S and n/S keep docs/dev/model.md's S: the paper's S
// (21-58 mm^2, Table 3) is far smaller than a 33 mm chip, so it is not the chip's area.
void outline(const ParticleState& p, const BondState& bonds, const std::vector<CrackEvent>& cracks,
             const std::vector<uint32_t>& initial_bonds, const std::vector<uint8_t>& boundary,
             const CutAnalysisParams& cp, CutAnalysis& a) {
  const FragmentResult o = outlined_fragments(p, bonds, cracks, boundary, initial_bonds,
                                              0.5 * a.link_distance, cp.max_penetration);
  a.outlined_done = true;
  a.outlined_fragments = static_cast<int>(o.fragments.size());
  if (!o.fragments.empty()) a.outlined_chip = o.fragments.front();
}

}  // namespace

double mean_diameter(const ParticleState& p) {
  if (p.size() == 0) return 0.0;
  double s = 0;
  for (double r : p.r) s += 2.0 * r;
  return s / static_cast<double>(p.size());
}

double cutting_work(const ForceHistory& force, double max_penetration, double* travel) {
  if (force.penetration.size() != force.fc.size())
    throw std::runtime_error("cutting_work: force history has " +
                             std::to_string(force.penetration.size()) + " penetrations but " +
                             std::to_string(force.fc.size()) + " forces");
  double w = 0, first = 0, last = 0;
  bool have = false;
  for (size_t k = 0; k < force.fc.size(); ++k) {
    const double x = force.penetration[k];
    if (k > 0 && x < force.penetration[k - 1]) {
      std::ostringstream s;
      s << "cutting_work: penetration decreases at sample " << k << " (" << force.penetration[k - 1]
        << " -> " << x << " m)";
      throw std::runtime_error(s.str());
    }
    if (x < 0.0 || x > max_penetration) continue;
    if (have) w += 0.5 * (force.fc[k] + force.fc[k - 1]) * (x - force.penetration[k - 1]);
    if (!have) first = x;
    last = x;
    have = true;
  }
  if (travel) *travel = have ? last - first : 0.0;
  return w;
}

CutAnalysis analyse_cut(const ParticleState& p, const BondState& bonds,
                        const std::vector<CrackEvent>& cracks, const FragmentResult& frags,
                        const std::vector<uint32_t>& initial_bonds, PickPoint tip,
                        const ForceHistory& force, const CutAnalysisParams& cp,
                        const std::vector<uint8_t>* boundary) {
  check(p, bonds, cracks, frags, initial_bonds, cp);
  CutAnalysis a;
  const double dbar = mean_diameter(p);
  a.seed_distance = cp.seed_distance > 0 ? cp.seed_distance : 3.0 * dbar;
  a.touch_tolerance = cp.touch_tolerance > 0 ? cp.touch_tolerance : 0.1 * dbar;
  a.link_distance = cp.link_distance > 0 ? cp.link_distance : 1.5 * dbar;
  a.radial_min_length = cp.radial_min_length > 0 ? cp.radial_min_length : 3.0 * dbar;
  if (p.size() > 0 && !(a.link_distance > 0.0))
    fail("link_distance is 0 and the discs have zero radius");

  for (const CrackEvent& c : cracks) {
    if (c.penetration > cp.max_penetration) continue;
    (c.type == CrackType::kTensile ? a.tensile : a.shear) += 1;
  }
  a.fragments = frags.fragments;
  a.main_chip_length = frags.fragments.empty() ? 0.0 : frags.fragments.front().feret;
  a.crushed_area = frags.crushed_area;
  find_zone(p, bonds, initial_bonds, tip, cp, a);
  find_radial(p, cracks, cp, a);

  a.cut_area = frags.crushed_area;
  for (const Fragment& f : frags.fragments) a.cut_area += f.area;
  a.cut_area_bulk = a.cut_area / (1.0 - cp.porosity);
  a.bulk_area_for_energy = cp.bulk_area_for_energy;
  const double s = cp.bulk_area_for_energy ? a.cut_area_bulk : a.cut_area;  // [m^2]
  const double nan = std::numeric_limits<double>::quiet_NaN();

  a.work = cutting_work(force, cp.max_penetration, &a.travel);
  if (cp.work >= 0) a.work = cp.work;
  a.mean_force = a.travel > 0 ? a.work / a.travel : nan;
  a.se_crack_proxy = s > 0 ? (a.tensile + a.shear) / (s * 1e6) : nan;
  a.se_work = s > 0 && a.travel > 0 ? a.work / (s * cp.thickness) : nan;
  a.se_force = a.mean_force / (cp.cut_depth * cp.thickness);
  if (boundary) outline(p, bonds, cracks, initial_bonds, *boundary, cp, a);
  return a;
}

nlohmann::json to_json(const CutAnalysis& a) {
  using nlohmann::json;
  auto num = [](double v) { return std::isfinite(v) ? json(v) : json(nullptr); };
  const double mm = 1e3, mm2 = 1e6;
  json frags = json::array();
  for (const Fragment& f : a.fragments)
    frags.push_back({{"discs", f.discs},
                     {"area_mm2", f.area * mm2},
                     {"feret_mm", f.feret * mm},
                     {"centroid_mm", {f.cx * mm, f.cy * mm}}});
  json j;
  j["cracks"] = {{"tensile", a.tensile}, {"shear", a.shear}, {"total", a.tensile + a.shear}};
  j["fragments"] = frags;
  j["main_chip_length_mm"] = a.main_chip_length * mm;
  j["crushed_area_mm2"] = a.crushed_area * mm2;
  j["crushing_zone_area_mm2"] = a.zone_area * mm2;
  j["crushing_zone_hull_area_mm2"] = a.zone_hull_area * mm2;
  j["crushing_zone_discs"] = a.zone_discs;
  j["radial_cracks"] = a.radial_cracks;
  j["radial_branches"] = a.radial_branches;
  j["crack_chains"] = a.crack_chains;
  j["cut_area_mm2"] = a.cut_area * mm2;
  j["cut_area_bulk_mm2"] = a.cut_area_bulk * mm2;
  j["work_J"] = a.work;
  j["mean_cutting_force_N"] = num(a.mean_force);
  j["specific_energy"] = {{"crack_proxy_per_mm2", num(a.se_crack_proxy)},
                          {"work_MJ_per_m3", num(a.se_work * 1e-6)},
                          {"force_over_section_MJ_per_m3", num(a.se_force * 1e-6)},
                          {"area_basis", a.bulk_area_for_energy ? "bulk" : "solid"}};
  if (a.outlined_done) {
    const Fragment& f = a.outlined_chip;
    j["outlined_chip"] = {{"length_mm", f.feret * mm},
                          {"area_mm2", f.area * mm2},
                          {"discs", f.discs},
                          {"centroid_mm", {f.cx * mm, f.cy * mm}},
                          {"fragments", a.outlined_fragments},
                          {"seal_radius_mm", 0.5 * a.link_distance * mm}};
    j["outlined_chip_length_mm"] = f.feret * mm;
  }
  j["definitions_used_mm"] = {{"seed_distance", a.seed_distance * mm},
                              {"touch_tolerance", a.touch_tolerance * mm},
                              {"link_distance", a.link_distance * mm},
                              {"radial_min_length", a.radial_min_length * mm}};
  return j;
}

}  // namespace rockcut
