// rockcut: discs stored along a space-filling curve (see order.hpp).
#include "engine/order.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "engine/fields.hpp"

namespace rockcut {
namespace {

// The Morton (Z-order) code of cell (cx, cy): the bits of the two interleaved.
uint64_t morton(uint32_t cx, uint32_t cy) {
  auto spread = [](uint64_t v) {
    v &= 0xffffffffull;
    v = (v | (v << 16)) & 0x0000ffff0000ffffull;
    v = (v | (v << 8)) & 0x00ff00ff00ff00ffull;
    v = (v | (v << 4)) & 0x0f0f0f0f0f0f0f0full;
    v = (v | (v << 2)) & 0x3333333333333333ull;
    v = (v | (v << 1)) & 0x5555555555555555ull;
    return v;
  };
  return spread(cx) | (spread(cy) << 1);
}

// Sorts the entries [a, b) of a pair list (its indices already renamed) by (i, j),
// appending their old positions to from.
void sorted_run(const ContactList& c, size_t a, size_t b, std::vector<uint32_t>& from) {
  const size_t first = from.size();
  for (size_t k = a; k < b; ++k) from.push_back(uint32_t(k));
  std::sort(from.begin() + first, from.end(), [&c](uint32_t u, uint32_t v) {
    return c.i[u] != c.i[v] ? c.i[u] < c.i[v] : c.j[u] < c.j[v];
  });
}

}  // namespace

std::vector<uint32_t> spatial_order(const ParticleState& p) {
  const size_t n = p.size();
  std::vector<uint32_t> from(n);
  std::iota(from.begin(), from.end(), 0u);
  if (n < 2) return from;
  double x0 = 1e300, y0 = 1e300, rmax = 0.0;
  for (size_t k = 0; k < n; ++k) {
    x0 = std::min(x0, p.x[k]);
    y0 = std::min(y0, p.y[k]);
    rmax = std::max(rmax, p.r[k]);
  }
  // Cells of about a disc: the curve's order within a cell does not matter.
  const double cell = rmax > 0.0 ? 2.0 * rmax : 1.0;
  std::vector<uint64_t> key(n);
  for (size_t k = 0; k < n; ++k) {
    const double fx = std::min((p.x[k] - x0) / cell, 4.0e9),
                 fy = std::min((p.y[k] - y0) / cell, 4.0e9);
    key[k] = morton(uint32_t(fx), uint32_t(fy));
  }
  std::stable_sort(from.begin(), from.end(),
                   [&key](uint32_t a, uint32_t b) { return key[a] < key[b]; });
  return from;
}

void reorder(Model& m, const std::vector<uint32_t>& from) {
  const size_t n = m.p.size();
  std::vector<uint32_t> to(n);
  for (size_t k = 0; k < n; ++k) to[from[k]] = uint32_t(k);
  fields::gather(m.p, from);
  if (m.x_ref.size() == n) {
    std::vector<double> xr(n), yr(n);
    for (size_t k = 0; k < n; ++k) xr[k] = m.x_ref[from[k]], yr[k] = m.y_ref[from[k]];
    m.x_ref = std::move(xr);
    m.y_ref = std::move(yr);
  }
  // Bonds renamed, then sorted by their discs' new indices (the engine reads them in
  // that order); the pairs follow their bonds.
  BondState& b = m.bonds;
  for (size_t q = 0; q < b.size(); ++q) b.i[q] = to[b.i[q]], b.j[q] = to[b.j[q]];
  std::vector<uint32_t> bond_from(b.size());
  std::iota(bond_from.begin(), bond_from.end(), 0u);
  std::stable_sort(bond_from.begin(), bond_from.end(), [&b](uint32_t u, uint32_t v) {
    return b.i[u] != b.i[v] ? b.i[u] < b.i[v] : b.j[u] < b.j[v];
  });
  std::vector<int32_t> bond_to(b.size());
  for (size_t q = 0; q < b.size(); ++q) bond_to[bond_from[q]] = int32_t(q);
  fields::gather(b, bond_from);
  ContactList& c = m.contacts;
  for (size_t k = 0; k < c.size(); ++k) {
    c.i[k] = to[c.i[k]];
    c.j[k] = to[c.j[k]];
    if (c.bond[k] >= 0) c.bond[k] = bond_to[c.bond[k]];
  }
  std::vector<uint32_t> pair_from;
  pair_from.reserve(c.size());
  sorted_run(c, 0, c.bonded, pair_from);
  sorted_run(c, c.bonded, c.size(), pair_from);
  fields::gather(c, pair_from);
  for (uint32_t& q : m.wall_contacts.p) q = to[q];  // their order is by disc id: unchanged
  for (CrackEvent& e : m.cracks) {
    if (e.i < n) e.i = to[e.i];
    if (e.j < n) e.j = to[e.j];
  }
}

void reorder_spatially(Model& m) { reorder(m, spatial_order(m.p)); }

}  // namespace rockcut
