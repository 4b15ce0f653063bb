// rockcut: cell-list neighbour search and the persistent contact lists.
#include "engine/neighbor.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>

#include "engine/parallel.hpp"
#include "kernels/wall_geometry.hpp"

namespace rockcut {
namespace {

// Counting sort of the discs into square cells of side 2 r_max + skin.
void build_cells(const ParticleState& p, double skin, Scratch& s) {
  const size_t n = p.size();
  double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300, rmax = 0;
  for (size_t k = 0; k < n; ++k) {
    xmin = std::min(xmin, p.x[k]);
    xmax = std::max(xmax, p.x[k]);
    ymin = std::min(ymin, p.y[k]);
    ymax = std::max(ymax, p.y[k]);
    rmax = std::max(rmax, p.r[k]);
  }
  s.cell = 2.0 * rmax + skin;
  s.ox = xmin;
  s.oy = ymin;
  // A runaway disc far away must not make the grid huge: cap the cell count and
  // grow the cells instead.
  const double w = xmax - xmin, h = ymax - ymin;
  s.nx = static_cast<int>(std::min(w / s.cell, 4095.0)) + 1;
  s.ny = static_cast<int>(std::min(h / s.cell, 4095.0)) + 1;
  s.cell = std::max({s.cell, w / s.nx * (1.0 + 1e-12), h / s.ny * (1.0 + 1e-12)});
  const double max_cells = std::max(64.0, 4.0 * double(n));
  if (double(s.nx) * s.ny > max_cells) {
    s.cell = std::max(s.cell, std::max(w, h) / std::sqrt(max_cells));
    s.nx = static_cast<int>(w / s.cell) + 1;
    s.ny = static_cast<int>(h / s.cell) + 1;
  }
  const size_t nc = size_t(s.nx) * s.ny;
  s.cell_start.assign(nc + 1, 0);
  s.cell_items.resize(n);
  std::vector<uint32_t> cell_of(n);
  for (size_t k = 0; k < n; ++k) {
    int cx = std::min(s.nx - 1, static_cast<int>((p.x[k] - s.ox) / s.cell));
    int cy = std::min(s.ny - 1, static_cast<int>((p.y[k] - s.oy) / s.cell));
    cell_of[k] = uint32_t(cy) * s.nx + cx;
    ++s.cell_start[cell_of[k] + 1];
  }
  for (size_t c = 0; c < nc; ++c) s.cell_start[c + 1] += s.cell_start[c];
  std::vector<uint32_t> fill(s.cell_start.begin(), s.cell_start.end() - 1);
  for (size_t k = 0; k < n; ++k) s.cell_items[fill[cell_of[k]]++] = static_cast<uint32_t>(k);
}

// Candidate pairs i < j within r_i + r_j + skin, sorted by key.
void candidate_pairs(const ParticleState& p, double skin, Scratch& s, std::vector<uint64_t>& out) {
  const int nthreads = omp_get_max_threads();
  s.pairs.resize(nthreads);
  const long n = static_cast<long>(p.size());
#pragma omp parallel if (n > kParallelMinDiscs)
  {
    std::vector<uint64_t>& mine = s.pairs[omp_get_thread_num()];
    mine.clear();
#pragma omp for schedule(static)
    for (long i = 0; i < n; ++i) {
      const size_t first = mine.size();
      const int cx = std::min(s.nx - 1, static_cast<int>((p.x[i] - s.ox) / s.cell));
      const int cy = std::min(s.ny - 1, static_cast<int>((p.y[i] - s.oy) / s.cell));
      for (int gy = std::max(0, cy - 1); gy <= std::min(s.ny - 1, cy + 1); ++gy)
        for (int gx = std::max(0, cx - 1); gx <= std::min(s.nx - 1, cx + 1); ++gx) {
          const uint32_t c = uint32_t(gy) * s.nx + gx;
          for (uint32_t q = s.cell_start[c]; q < s.cell_start[c + 1]; ++q) {
            const uint32_t j = s.cell_items[q];
            if (j <= static_cast<uint32_t>(i)) continue;
            const double dx = p.x[j] - p.x[i], dy = p.y[j] - p.y[i];
            const double cut = p.r[i] + p.r[j] + skin;
            if (dx * dx + dy * dy < cut * cut) mine.push_back(pair_key(uint32_t(i), j));
          }
        }
      std::sort(mine.begin() + first, mine.end());
    }
  }
  out.clear();
  for (auto& v : s.pairs) out.insert(out.end(), v.begin(), v.end());
}

// New list = candidates plus old intact-bonded pairs, with old state carried by key.
void merge_contacts(const std::vector<uint64_t>& cand, const BondState& b, ContactList& c) {
  std::vector<uint64_t> keep;
  for (size_t k = 0; k < c.size(); ++k)
    if (c.bond[k] >= 0 && b.intact[c.bond[k]]) keep.push_back(pair_key(c.i[k], c.j[k]));
  std::vector<uint64_t> keys;
  keys.reserve(cand.size() + keep.size());
  std::set_union(cand.begin(), cand.end(), keep.begin(), keep.end(), std::back_inserter(keys));
  ContactList out;
  out.resize(keys.size());
  size_t o = 0;
  for (size_t k = 0; k < keys.size(); ++k) {
    out.i[k] = uint32_t(keys[k] >> 32);
    out.j[k] = uint32_t(keys[k] & 0xffffffffu);
    while (o < c.size() && pair_key(c.i[o], c.j[o]) < keys[k]) ++o;
    if (o < c.size() && pair_key(c.i[o], c.j[o]) == keys[k]) {
      out.fn[k] = c.fn[o];
      out.fs[k] = c.fs[o];
      out.bond[k] = c.bond[o];
    }
  }
  c = std::move(out);
}

// CSR adjacency: contacts of each disc in contact order, so the gather sums in a
// fixed order whatever the thread count.
void build_adjacency(size_t n, ContactList& c) {
  c.adj_start.assign(n + 1, 0);
  for (size_t k = 0; k < c.size(); ++k) {
    ++c.adj_start[c.i[k] + 1];
    ++c.adj_start[c.j[k] + 1];
  }
  for (size_t q = 0; q < n; ++q) c.adj_start[q + 1] += c.adj_start[q];
  c.adj_idx.resize(c.adj_start[n]);
  c.adj_sign.resize(c.adj_start[n]);
  std::vector<uint32_t> fill(c.adj_start.begin(), c.adj_start.end() - 1);
  for (size_t k = 0; k < c.size(); ++k) {
    uint32_t a = fill[c.i[k]]++, bq = fill[c.j[k]]++;
    c.adj_idx[a] = static_cast<uint32_t>(k);
    c.adj_sign[a] = -1;
    c.adj_idx[bq] = static_cast<uint32_t>(k);
    c.adj_sign[bq] = 1;
  }
}

// Disc-wall candidates within r + skin, old shear history carried by key.
void rebuild_wall_contacts(Model& m) {
  const ParticleState& p = m.p;
  WallContactList out;
  size_t o = 0;
  const WallContactList& old = m.wall_contacts;
  for (size_t k = 0; k < p.size(); ++k) {
    for (size_t w = 0; w < m.walls.walls.size(); ++w) {
      const Wall& wl = m.walls.walls[w];
      const kernels::Closest q =
          wl.shape == WallShape::kSegment
              ? kernels::closest_on_segment(p.x[k], p.y[k], wl.ax, wl.ay, wl.bx, wl.by)
              : kernels::closest_on_arc(p.x[k], p.y[k], wl.cx, wl.cy, wl.rho, wl.a0, wl.a1);
      const double cut = p.r[k] + m.skin;
      if (q.d2 >= cut * cut) continue;
      const uint64_t key = pair_key(uint32_t(k), uint32_t(w));
      while (o < old.size() && pair_key(old.p[o], old.w[o]) < key) ++o;
      const bool found = o < old.size() && pair_key(old.p[o], old.w[o]) == key;
      out.p.push_back(uint32_t(k));
      out.w.push_back(uint32_t(w));
      out.fn.push_back(found ? old.fn[o] : 0.0);
      out.fs.push_back(found ? old.fs[o] : 0.0);
    }
  }
  m.wall_contacts = std::move(out);
}

void end_points(const Wall& w, double& ax, double& ay, double& bx, double& by) {
  if (w.shape == WallShape::kSegment) {
    ax = w.ax;
    ay = w.ay;
    bx = w.bx;
    by = w.by;
  } else {
    ax = w.cx + w.rho * std::cos(w.a0);
    ay = w.cy + w.rho * std::sin(w.a0);
    bx = w.cx + w.rho * std::cos(w.a1);
    by = w.cy + w.rho * std::sin(w.a1);
  }
}

}  // namespace

void link_wall_ends(const WallSet& ws, Scratch& s) {
  const size_t nw = ws.walls.size();
  s.own_a.assign(nw, 1);
  s.own_b.assign(nw, 1);
  auto same = [](double x1, double y1, double x2, double y2) {
    return std::hypot(x1 - x2, y1 - y2) < 1e-9;
  };
  for (size_t u = 0; u < nw; ++u)
    for (size_t v = 0; v < u; ++v) {
      if (ws.walls[u].group != ws.walls[v].group) continue;
      double ua[4], va[4];
      end_points(ws.walls[u], ua[0], ua[1], ua[2], ua[3]);
      end_points(ws.walls[v], va[0], va[1], va[2], va[3]);
      // The later wall gives up a vertex it shares with an earlier one.
      for (int eu = 0; eu < 2; ++eu)
        for (int ev = 0; ev < 2; ++ev)
          if (same(ua[2 * eu], ua[2 * eu + 1], va[2 * ev], va[2 * ev + 1]))
            (eu == 0 ? s.own_a : s.own_b)[u] = 0;
    }
}

void build_gather_plan(size_t n, const ContactList& c, Scratch& s) {
  s.row.assign(n + 1, 0);
  s.col.assign(n + 1, 0);
  for (size_t k = 0; k < c.size(); ++k) {
    ++s.row[c.i[k] + 1];
    ++s.col[c.j[k] + 1];
  }
  for (size_t q = 0; q < n; ++q) {
    s.row[q + 1] += s.row[q];
    s.col[q + 1] += s.col[q];
  }
  s.col_idx.resize(c.size());
  std::vector<uint32_t>& fill = s.pairs_fill;
  fill.assign(s.col.begin(), s.col.end() - 1);
  for (size_t k = 0; k < c.size(); ++k) s.col_idx[fill[c.j[k]]++] = static_cast<uint32_t>(k);
}

void rebuild_neighbours(Model& m, Scratch& s) {
  std::vector<uint64_t> cand;
  if (m.p.size() > 0) {
    build_cells(m.p, m.skin, s);
    candidate_pairs(m.p, m.skin, s, cand);
  }
  merge_contacts(cand, m.bonds, m.contacts);
  build_adjacency(m.p.size(), m.contacts);
  build_gather_plan(m.p.size(), m.contacts, s);
  if (!m.walls.empty()) {
    link_wall_ends(m.walls, s);
    rebuild_wall_contacts(m);
  }
  m.x_ref = m.p.x;
  m.y_ref = m.p.y;
  m.wall_travel = 0.0;
  m.need_rebuild = false;
}

bool needs_rebuild(const Model& m, double max_disp2) {
  const double d = std::sqrt(max_disp2);
  return m.need_rebuild || 2.0 * d >= m.skin || d + m.wall_travel >= m.skin;
}

std::vector<uint64_t> brute_force_pairs(const ParticleState& p, double skin) {
  std::vector<uint64_t> out;
  for (uint32_t i = 0; i < p.size(); ++i)
    for (uint32_t j = i + 1; j < p.size(); ++j) {
      const double dx = p.x[j] - p.x[i], dy = p.y[j] - p.y[i];
      const double cut = p.r[i] + p.r[j] + skin;
      if (dx * dx + dy * dy < cut * cut) out.push_back(pair_key(i, j));
    }
  return out;
}

}  // namespace rockcut
