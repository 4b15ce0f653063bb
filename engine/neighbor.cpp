// rockcut: cell-list neighbour search and the persistent contact lists.
#include "engine/neighbor.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>

#include "engine/fields.hpp"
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
  s.cell_of.resize(n);
  for (size_t k = 0; k < n; ++k) {
    const int cx = std::min(s.nx - 1, static_cast<int>((p.x[k] - s.ox) / s.cell));
    const int cy = std::min(s.ny - 1, static_cast<int>((p.y[k] - s.oy) / s.cell));
    s.cell_of[k] = uint32_t(cy) * s.nx + cx;
    ++s.cell_start[s.cell_of[k] + 1];
  }
  for (size_t c = 0; c < nc; ++c) s.cell_start[c + 1] += s.cell_start[c];
  std::vector<uint32_t> fill(s.cell_start.begin(), s.cell_start.end() - 1);
  for (size_t k = 0; k < n; ++k) s.cell_items[fill[s.cell_of[k]]++] = static_cast<uint32_t>(k);
  // The discs again in cell order, so that the candidate scan reads each row of three
  // cells as one contiguous run.
  s.cell_discs.resize(n);
  for (size_t q = 0; q < n; ++q) {
    const uint32_t k = s.cell_items[q];
    s.cell_discs[q] = CellDisc{p.x[k], p.y[k], p.r[k], p.id[k], k};
  }
}

// Disc i's candidates of higher id among cell discs [a, b), appended to row in cell
// order. Every disc is written and the count grows only where it passes, so the loop has
// no branch on the test: it passes about half the time, which no predictor can follow.
size_t scan_cells(const CellDisc* __restrict c, uint32_t a, uint32_t b, uint32_t i,
                  const CellDisc& di, double skin, uint64_t* __restrict row, size_t count) {
  for (uint32_t q = a; q < b; ++q) {
    const double dx = c[q].x - di.x, dy = c[q].y - di.y, cut = di.r + c[q].r + skin;
    row[count] = pair_key(i, c[q].index);
    count += size_t((c[q].id > di.id) & (dx * dx + dy * dy < cut * cut));
  }
  return count;
}

// Candidate keys (i, j) within r_i + r_j + skin, i the disc of the lower id, sorted:
// disc i scans the 9 cells around it for partners of higher id, so each row is one
// disc's and the rows come in index order.
void candidate_pairs(const ParticleState& p, double skin, Scratch& s, std::vector<uint64_t>& out) {
  const int nthreads = omp_get_max_threads();
  s.pairs.resize(nthreads);
  for (auto& v : s.pairs) v.clear();  // a region of fewer threads leaves some unused
  const long n = static_cast<long>(p.size());
  const CellDisc* cells = s.cell_discs.data();
#pragma omp parallel if (n > kParallelMinDiscs)
  {
    std::vector<uint64_t>& mine = s.pairs[omp_get_thread_num()];
    mine.clear();
    std::vector<uint64_t> row;
#pragma omp for schedule(static)
    for (long i = 0; i < n; ++i) {
      const uint32_t c0 = s.cell_of[i];
      const int cx = int(c0 % uint32_t(s.nx)), cy = int(c0 / uint32_t(s.nx));
      const CellDisc di{p.x[i], p.y[i], p.r[i], p.id[i], uint32_t(i)};
      const int y0 = std::max(0, cy - 1), y1 = std::min(s.ny - 1, cy + 1);
      const uint32_t x0 = uint32_t(std::max(0, cx - 1)), x1 = uint32_t(std::min(s.nx - 1, cx + 1));
      // The three cells of a row are contiguous in cell order.
      size_t span = 0;
      for (int gy = y0; gy <= y1; ++gy)
        span += s.cell_start[gy * s.nx + x1 + 1] - s.cell_start[gy * s.nx + x0];
      if (row.size() < span) row.resize(span);
      size_t count = 0;
      for (int gy = y0; gy <= y1; ++gy)
        count = scan_cells(cells, s.cell_start[gy * s.nx + x0], s.cell_start[gy * s.nx + x1 + 1],
                           uint32_t(i), di, skin, row.data(), count);
      // Rows are short: insertion sort.
      for (size_t u = 1; u < count; ++u)
        for (size_t v = u; v > 0 && row[v - 1] > row[v]; --v) std::swap(row[v - 1], row[v]);
      mine.insert(mine.end(), row.begin(), row.begin() + long(count));
    }
  }
  out.clear();
  for (auto& v : s.pairs) out.insert(out.end(), v.begin(), v.end());
}

uint64_t key_of(const ContactList& c, size_t k) { return pair_key(c.i[k], c.j[k]); }

// The old entries in key order, split by whether they hold an intact bond: one merge of
// the list's two sorted segments (the bond list, with bonds broken since the last rebuild
// dead in it; the unbonded list, with pairs bonded since). Keys are unique in the list.
void split_by_bond(const ContactList& c, const BondState& b, std::vector<uint32_t>& keep,
                   std::vector<uint32_t>& loose) {
  keep.clear();
  loose.clear();
  size_t u = 0, v = c.bonded;
  const size_t n = c.size();
  while (u < c.bonded || v < n) {
    const bool first = v == n || (u < c.bonded && key_of(c, u) < key_of(c, v));
    const uint32_t k = uint32_t(first ? u++ : v++);
    (holds_bond(c, b, k) ? keep : loose).push_back(k);
  }
}

// The new list from the old one: the intact bonds (carried whole), then the candidates
// that are not bonded, with the old forces of those the old list had. Written into
// `next` (kept from rebuild to rebuild, so no allocation or zero fill once warm), then
// swapped in.
void merge_contacts(const std::vector<uint64_t>& cand, const BondState& b, ContactList& c,
                    Scratch& s) {
  std::vector<uint32_t>& keep = s.merge_keep;
  std::vector<uint32_t>& loose = s.merge_loose;
  split_by_bond(c, b, keep, loose);
  // Candidates minus the bonded keys, each carried from an old loose pair if there.
  constexpr uint32_t kNone = UINT32_MAX;
  std::vector<uint32_t>& from = s.merge_from;
  std::vector<uint64_t>& key = s.merge_key;  // a fresh pair's key, by its new index
  from.assign(keep.begin(), keep.end());
  key.assign(keep.size(), 0);
  size_t kb = 0, ko = 0;
  for (uint64_t k : cand) {
    while (kb < keep.size() && key_of(c, keep[kb]) < k) ++kb;
    if (kb < keep.size() && key_of(c, keep[kb]) == k) continue;
    while (ko < loose.size() && key_of(c, loose[ko]) < k) ++ko;
    const bool carried = ko < loose.size() && key_of(c, loose[ko]) == k;
    from.push_back(carried ? loose[ko] : kNone);
    key.push_back(k);
  }
  ContactList& next = s.next_contacts;
  const long n = static_cast<long>(from.size());
  next.resize(from.size());
#pragma omp parallel for schedule(static) if (n > 4 * kParallelMinDiscs)
  for (long k = 0; k < n; ++k) {
    const uint32_t o = from[k];
    const bool old = o != kNone;
    next.i[k] = old ? c.i[o] : uint32_t(key[k] >> 32);
    next.j[k] = old ? c.j[o] : uint32_t(key[k] & 0xffffffffu);
    next.fn[k] = old ? c.fn[o] : 0.0;
    next.fs[k] = old ? c.fs[o] : 0.0;
    next.bond[k] = old ? c.bond[o] : -1;
    next.pb_fn[k] = old ? c.pb_fn[o] : 0.0;
    next.pb_fs[k] = old ? c.pb_fs[o] : 0.0;
    next.pb_m[k] = old ? c.pb_m[o] : 0.0;
    next.fx[k] = next.fy[k] = 0.0;  // outputs of the next evaluation
    next.state[k] = 0;
  }
  next.bonded = keep.size();
  std::swap(c, next);
}

// The box around wall w within which a disc centre can be closer than r_max + skin.
void wall_box(const Wall& w, double reach, double b[4]) {
  if (w.shape == WallShape::kSegment) {
    b[0] = std::min(w.ax, w.bx), b[1] = std::max(w.ax, w.bx);
    b[2] = std::min(w.ay, w.by), b[3] = std::max(w.ay, w.by);
  } else {
    b[0] = w.cx - w.rho, b[1] = w.cx + w.rho, b[2] = w.cy - w.rho, b[3] = w.cy + w.rho;
  }
  b[0] -= reach, b[1] += reach, b[2] -= reach, b[3] += reach;
}

// Disc-wall candidates within r + skin, sorted by (disc id, wall), old forces carried.
void rebuild_wall_contacts(Model& m, Scratch& s) {
  const ParticleState& p = m.p;
  const WallContactList& old = m.wall_contacts;
  double rmax = 0.0;
  for (double r : p.r) rmax = std::max(rmax, r);
  std::vector<uint64_t>& keys = s.wall_keys;
  keys.clear();
  for (size_t w = 0; w < m.walls.walls.size(); ++w) {
    const Wall& wl = m.walls.walls[w];
    double b[4];
    wall_box(wl, rmax + m.skin, b);
    for (size_t k = 0; k < p.size(); ++k) {
      if (p.x[k] < b[0] || p.x[k] > b[1] || p.y[k] < b[2] || p.y[k] > b[3]) continue;
      const kernels::Closest q =
          wl.shape == WallShape::kSegment
              ? kernels::closest_on_segment(p.x[k], p.y[k], wl.ax, wl.ay, wl.bx, wl.by)
              : kernels::closest_on_arc(p.x[k], p.y[k], wl.cx, wl.cy, wl.rho, wl.a0, wl.a1);
      const double cut = p.r[k] + m.skin;
      if (q.d2 < cut * cut) keys.push_back(pair_key(p.id[k], uint32_t(w)));
    }
  }
  std::sort(keys.begin(), keys.end());
  // Disc index by id.
  uint32_t max_id = 0;
  for (uint32_t id : p.id) max_id = std::max(max_id, id);
  std::vector<uint32_t>& index = s.index_of_id;
  index.assign(size_t(max_id) + 1, 0);
  for (size_t k = 0; k < p.size(); ++k) index[p.id[k]] = uint32_t(k);
  WallContactList out;
  fields::resize(out, keys.size());
  size_t o = 0;
  for (size_t k = 0; k < keys.size(); ++k) {
    out.p[k] = index[keys[k] >> 32];
    out.w[k] = uint32_t(keys[k] & 0xffffffffu);
    while (o < old.size() && pair_key(p.id[old.p[o]], old.w[o]) < keys[k]) ++o;
    if (o < old.size() && pair_key(p.id[old.p[o]], old.w[o]) == keys[k]) {
      out.fn[k] = old.fn[o];
      out.fs[k] = old.fs[o];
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

void partition_bonds(Model& m) {
  ContactList& c = m.contacts;
  const BondState& b = m.bonds;
  std::vector<uint32_t> bonded, loose;
  for (uint32_t k = 0; k < c.size(); ++k) (holds_bond(c, b, k) ? bonded : loose).push_back(k);
  // Each list keeps its key order: merge the runs that came from either segment.
  auto by_key = [&c](uint32_t u, uint32_t v) { return key_of(c, u) < key_of(c, v); };
  std::inplace_merge(
      bonded.begin(),
      std::partition_point(bonded.begin(), bonded.end(), [&c](uint32_t k) { return k < c.bonded; }),
      bonded.end(), by_key);
  std::inplace_merge(
      loose.begin(),
      std::partition_point(loose.begin(), loose.end(), [&c](uint32_t k) { return k < c.bonded; }),
      loose.end(), by_key);
  std::vector<uint32_t> from(bonded);
  from.insert(from.end(), loose.begin(), loose.end());
  fields::gather(c, from);
  c.bonded = bonded.size();
}

void rebuild_neighbours(Model& m, Scratch& s) {
  std::vector<uint64_t>& cand = s.candidates;
  cand.clear();
  if (m.p.size() > 0) {
    build_cells(m.p, m.skin, s);
    candidate_pairs(m.p, m.skin, s, cand);
  }
  merge_contacts(cand, m.bonds, m.contacts, s);
  if (!m.walls.empty()) {
    link_wall_ends(m.walls, s);
    rebuild_wall_contacts(m, s);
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
    for (uint32_t j = 0; j < p.size(); ++j) {
      if (p.id[j] <= p.id[i]) continue;
      const double dx = p.x[j] - p.x[i], dy = p.y[j] - p.y[i];
      const double cut = p.r[i] + p.r[j] + skin;
      if (dx * dx + dy * dy < cut * cut) out.push_back(pair_key(i, j));
    }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace rockcut
