// rockcut: fragment labelling by union-find over intact bonds, and chip geometry.
#include "analysis/fragments.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>
#include <stdexcept>

namespace rockcut {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Union-find whose root is always the smallest index of its set, so roots and
// labels do not depend on the order in which bonds are visited.
struct DisjointSets {
  std::vector<uint32_t> parent;
  explicit DisjointSets(size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0u); }
  uint32_t find(uint32_t a) {
    while (parent[a] != a) {
      parent[a] = parent[parent[a]];  // path halving
      a = parent[a];
    }
    return a;
  }
  void unite(uint32_t a, uint32_t b) {
    a = find(a), b = find(b);
    if (a == b) return;
    if (a < b)
      parent[b] = a;
    else
      parent[a] = b;
  }
};

void check_inputs(const ParticleState& p, const BondState& bonds,
                  const std::vector<uint8_t>& boundary, const std::vector<uint32_t>& initial_bonds,
                  const FragmentParams& fp) {
  const size_t n = p.size();
  auto fail = [](const std::string& what) { throw std::runtime_error("find_fragments: " + what); };
  if (p.y.size() != n || p.r.size() != n) fail("particle arrays x, y, r differ in size");
  if (boundary.size() != n)
    fail("boundary has " + std::to_string(boundary.size()) + " entries for " + std::to_string(n) +
         " discs");
  if (initial_bonds.size() != n)
    fail("initial_bonds has " + std::to_string(initial_bonds.size()) + " entries for " +
         std::to_string(n) + " discs");
  if (bonds.j.size() != bonds.i.size() || bonds.intact.size() != bonds.i.size())
    fail("bond arrays i, j, intact differ in size");
  for (size_t b = 0; b < bonds.size(); ++b)
    if (bonds.i[b] >= n || bonds.j[b] >= n)
      fail("bond " + std::to_string(b) + " joins discs " + std::to_string(bonds.i[b]) + " and " +
           std::to_string(bonds.j[b]) + ", but there are " + std::to_string(n) + " discs");
  if (fp.min_discs < 1) fail("min_discs = " + std::to_string(fp.min_discs) + " must be >= 1");
}

double cross(double ox, double oy, double ax, double ay, double bx, double by) {
  return (ax - ox) * (by - oy) - (ay - oy) * (bx - ox);
}

// Distance from (px, py) to segment a-b.
double segment_distance(double px, double py, double ax, double ay, double bx, double by) {
  const double ex = bx - ax, ey = by - ay, len2 = ex * ex + ey * ey;
  double s = len2 > 0 ? ((px - ax) * ex + (py - ay) * ey) / len2 : 0.0;
  s = std::clamp(s, 0.0, 1.0);
  return std::hypot(px - ax - s * ex, py - ay - s * ey);
}

double wall_distance(const Wall& w, double px, double py) {
  if (w.shape == WallShape::kSegment) return segment_distance(px, py, w.ax, w.ay, w.bx, w.by);
  const double a = std::atan2(py - w.cy, px - w.cx);
  double t = std::fmod(a - w.a0, 2.0 * kPi);
  if (t < 0) t += 2.0 * kPi;
  if (t <= w.a1 - w.a0) return std::abs(std::hypot(px - w.cx, py - w.cy) - w.rho);
  const double d0 =
      std::hypot(px - w.cx - w.rho * std::cos(w.a0), py - w.cy - w.rho * std::sin(w.a0));
  const double d1 =
      std::hypot(px - w.cx - w.rho * std::cos(w.a1), py - w.cy - w.rho * std::sin(w.a1));
  return std::min(d0, d1);
}

}  // namespace

std::vector<uint32_t> convex_hull(const std::vector<double>& x, const std::vector<double>& y) {
  std::vector<uint32_t> idx(x.size());
  std::iota(idx.begin(), idx.end(), 0u);
  std::sort(idx.begin(), idx.end(), [&](uint32_t a, uint32_t b) {
    return x[a] < x[b] || (x[a] == x[b] && (y[a] < y[b] || (y[a] == y[b] && a < b)));
  });
  if (idx.size() < 3) return idx;
  std::vector<uint32_t> h(2 * idx.size());
  size_t k = 0;
  for (uint32_t i : idx) {  // lower hull
    while (k >= 2 && cross(x[h[k - 2]], y[h[k - 2]], x[h[k - 1]], y[h[k - 1]], x[i], y[i]) <= 0)
      --k;
    h[k++] = i;
  }
  for (size_t t = idx.size() - 1, lo = k + 1; t-- > 0;) {  // upper hull
    const uint32_t i = idx[t];
    while (k >= lo && cross(x[h[k - 2]], y[h[k - 2]], x[h[k - 1]], y[h[k - 1]], x[i], y[i]) <= 0)
      --k;
    h[k++] = i;
  }
  h.resize(k - 1);
  return h;
}

double polygon_area(const std::vector<double>& x, const std::vector<double>& y,
                    const std::vector<uint32_t>& idx) {
  double a = 0;
  for (size_t k = 0; k < idx.size(); ++k) {
    const uint32_t i = idx[k], j = idx[(k + 1) % idx.size()];
    a += x[i] * y[j] - x[j] * y[i];
  }
  return 0.5 * std::abs(a);
}

double polygon_perimeter(const std::vector<double>& x, const std::vector<double>& y,
                         const std::vector<uint32_t>& idx) {
  if (idx.size() < 2) return 0.0;
  double s = 0;
  for (size_t k = 0; k < idx.size(); ++k) {
    const uint32_t i = idx[k], j = idx[(k + 1) % idx.size()];
    s += std::hypot(x[j] - x[i], y[j] - y[i]);
  }
  return s;  // two points: there and back, the perimeter of a segment as a convex set
}

double feret_diameter(const std::vector<double>& x, const std::vector<double>& y,
                      const std::vector<double>& r) {
  const size_t n = x.size();
  if (n == 0) return 0.0;
  std::vector<uint32_t> cand;
  const std::vector<uint32_t> hull = convex_hull(x, y);
  if (hull.size() < 3) {
    cand.resize(n);  // collinear centres: no interior, pair them all
    std::iota(cand.begin(), cand.end(), 0u);
  } else {
    // A disc inside the hull at depth D is beaten in every direction by a hull
    // vertex disc unless r_j - D >= min hull radius; see the header.
    double rmin = r[hull[0]];
    for (uint32_t k : hull) rmin = std::min(rmin, r[k]);
    std::vector<char> on_hull(n, 0);
    for (uint32_t k : hull) on_hull[k] = 1;
    for (uint32_t j = 0; j < n; ++j) {
      if (on_hull[j]) {
        cand.push_back(j);
        continue;
      }
      double depth = std::numeric_limits<double>::infinity();
      for (size_t e = 0; e < hull.size(); ++e) {
        const uint32_t a = hull[e], b = hull[(e + 1) % hull.size()];
        const double len = std::hypot(x[b] - x[a], y[b] - y[a]);
        depth = std::min(depth, cross(x[a], y[a], x[b], y[b], x[j], y[j]) / len);
      }
      if (r[j] - depth >= rmin - 1e-12 * (1.0 + rmin)) cand.push_back(j);
    }
  }
  double best = 0;
  for (size_t a = 0; a < cand.size(); ++a)
    for (size_t b = a; b < cand.size(); ++b) {
      const uint32_t i = cand[a], j = cand[b];
      best = std::max(best, std::hypot(x[i] - x[j], y[i] - y[j]) + r[i] + r[j]);
    }
  return best;
}

std::vector<uint32_t> bonds_per_disc(const BondState& bonds, size_t n_discs, bool intact_only) {
  std::vector<uint32_t> c(n_discs, 0);
  for (size_t b = 0; b < bonds.size(); ++b) {
    if (intact_only && !bonds.intact[b]) continue;
    if (bonds.i[b] >= n_discs || bonds.j[b] >= n_discs)
      throw std::runtime_error("bonds_per_disc: bond " + std::to_string(b) +
                               " joins a disc index >= " + std::to_string(n_discs));
    ++c[bonds.i[b]];
    ++c[bonds.j[b]];
  }
  return c;
}

std::vector<uint8_t> discs_touching_walls(const ParticleState& p, const WallSet& walls,
                                          const std::vector<int>& groups, double tol) {
  std::vector<uint8_t> out(p.size(), 0);
  for (const Wall& w : walls.walls) {
    if (std::find(groups.begin(), groups.end(), w.group) == groups.end()) continue;
    for (size_t i = 0; i < p.size(); ++i)
      if (wall_distance(w, p.x[i], p.y[i]) <= p.r[i] + tol) out[i] = 1;
  }
  return out;
}

// Disc count, area, area-weighted centroid and Feret length of each chip.
static std::vector<Fragment> chip_stats(const ParticleState& p,
                                        const std::vector<uint32_t>& chip_roots,
                                        const std::vector<std::vector<uint32_t>>& members) {
  std::vector<Fragment> chips(chip_roots.size());
  std::vector<double> cx, cy, cr;
  for (size_t k = 0; k < chips.size(); ++k) {
    Fragment& f = chips[k];
    f.first_disc = chip_roots[k];
    f.discs = static_cast<int>(members[k].size());
    cx.clear(), cy.clear(), cr.clear();
    for (uint32_t i : members[k]) {
      const double a = kPi * p.r[i] * p.r[i];
      f.area += a;
      f.cx += a * p.x[i];
      f.cy += a * p.y[i];
      cx.push_back(p.x[i]), cy.push_back(p.y[i]), cr.push_back(p.r[i]);
    }
    f.cx /= f.area;
    f.cy /= f.area;
    f.feret = feret_diameter(cx, cy, cr);
  }
  return chips;
}

FragmentResult find_fragments(const ParticleState& p, const BondState& bonds,
                              const std::vector<uint8_t>& boundary,
                              const std::vector<uint32_t>& initial_bonds,
                              const FragmentParams& fp) {
  check_inputs(p, bonds, boundary, initial_bonds, fp);
  const size_t n = p.size();
  DisjointSets sets(n);
  std::vector<uint32_t> degree(n, 0);
  for (size_t b = 0; b < bonds.size(); ++b) {
    if (!bonds.intact[b]) continue;
    sets.unite(bonds.i[b], bonds.j[b]);
    ++degree[bonds.i[b]];
    ++degree[bonds.j[b]];
  }
  // Per root: is it the body, and how many members.
  std::vector<char> root_body(n, 0);
  std::vector<uint32_t> root_size(n, 0);
  std::vector<uint32_t> root(n);
  for (uint32_t i = 0; i < n; ++i) {
    root[i] = sets.find(i);
    if (degree[i] == 0) continue;
    ++root_size[root[i]];
    if (boundary[i]) root_body[root[i]] = 1;
  }
  FragmentResult res;
  res.id.assign(n, kCrushed);
  std::vector<uint32_t> chip_roots;
  for (uint32_t i = 0; i < n; ++i) {
    if (degree[i] == 0) {
      // No intact bond: crushed if it ever had one, else body or loose filler.
      res.id[i] = initial_bonds[i] > 0 ? kCrushed : (boundary[i] ? kRockBody : kUnbonded);
    } else if (root_body[root[i]]) {
      res.id[i] = kRockBody;
    } else if (root_size[root[i]] < static_cast<uint32_t>(fp.min_discs)) {
      res.id[i] = kCrushed;
    } else {
      res.id[i] = 1;  // a chip; numbered below
      if (root[i] == i) chip_roots.push_back(i);
    }
  }
  // Chip statistics, members gathered per root in index order.
  std::vector<int> slot(n, -1);
  for (size_t k = 0; k < chip_roots.size(); ++k) slot[chip_roots[k]] = static_cast<int>(k);
  std::vector<std::vector<uint32_t>> members(chip_roots.size());
  for (uint32_t i = 0; i < n; ++i) {
    if (res.id[i] == kRockBody) ++res.body_discs;
    if (res.id[i] == kCrushed) {
      ++res.crushed_discs;
      res.crushed_area += kPi * p.r[i] * p.r[i];
    }
    if (res.id[i] >= 1) members[slot[root[i]]].push_back(i);
  }
  std::vector<Fragment> chips = chip_stats(p, chip_roots, members);
  std::vector<size_t> order(chips.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    if (chips[a].discs != chips[b].discs) return chips[a].discs > chips[b].discs;
    if (chips[a].area != chips[b].area) return chips[a].area > chips[b].area;
    return chips[a].first_disc < chips[b].first_disc;
  });
  std::vector<int> label(chips.size());
  for (size_t rank = 0; rank < order.size(); ++rank) {
    label[order[rank]] = static_cast<int>(rank) + 1;
    res.fragments.push_back(chips[order[rank]]);
  }
  for (uint32_t i = 0; i < n; ++i)
    if (res.id[i] >= 1) res.id[i] = label[slot[root[i]]];
  return res;
}

}  // namespace rockcut
