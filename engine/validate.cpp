// rockcut: the engine's invariants after a rebuild (validate.hpp).
#include "engine/validate.hpp"

#include <stdexcept>
#include <string>
#include <vector>

namespace rockcut {

namespace {

[[noreturn]] void broken(const std::string& what, size_t k) {
  throw std::logic_error("engine invariant broken (ROCKCUT_VALIDATE): " + what + " at pair " +
                         std::to_string(k));
}

uint64_t key(const ContactList& c, size_t k) { return (uint64_t(c.i[k]) << 32) | c.j[k]; }

// Both lists sorted by (i, j) without repeats, i the disc of the lower id; every intact
// bond in the bond list and none outside it. Between rebuilds the bond list may also hold
// bonds broken since the last one (dead lanes); right after a rebuild it holds none.
void check_pairs_of(const Model& m, bool rebuilt) {
  const ContactList& c = m.contacts;
  size_t intact_listed = 0;
  for (size_t k = 0; k < c.size(); ++k) {
    if (c.i[k] >= m.p.size() || c.j[k] >= m.p.size()) broken("a disc index past the discs", k);
    if (m.p.id[c.i[k]] >= m.p.id[c.j[k]]) broken("i is not the disc of the lower id", k);
    if (k > 0 && k != c.bonded && key(c, k - 1) >= key(c, k)) broken("a list out of order", k);
    const bool bond = holds_bond(c, m.bonds, k);
    if (bond && k >= c.bonded) broken("an intact bond outside the bond list", k);
    if (k < c.bonded && (rebuilt ? !bond : c.bond[k] < 0))
      broken(rebuilt ? "a pair without an intact bond in the bond list after a rebuild"
                     : "a pair without a bond in the bond list",
             k);
    if (c.bond[k] >= 0 && size_t(c.bond[k]) < m.bonds.size()) {
      const BondState& b = m.bonds;
      const size_t q = size_t(c.bond[k]);
      if (b.i[q] != c.i[k] || b.j[q] != c.j[k]) broken("a bond of other discs than its pair", k);
    }
    if (bond) ++intact_listed;
  }
  if (intact_listed != m.bonds.intact_count()) broken("an intact bond missing from the lists", 0);
}

// The plan lists every pair end once, each under its own disc.
void check_plan(const Model& m, const Scratch& s) {
  const ContactList& c = m.contacts;
  const GatherPlan& g = s.plan;
  const size_t n = m.p.size();
  if (g.start.size() != n + 1 || g.start[n] != 2 * c.size() || g.adj.size() != 2 * c.size())
    broken("the gather plan's size", 0);
  std::vector<char> seen(2 * c.size(), 0);
  for (size_t q = 0; q < n; ++q)
    for (uint32_t a = g.start[q]; a < g.start[q + 1]; ++a) {
      const uint32_t e = g.adj[a];
      const size_t k = e / 2;
      if (e >= seen.size() || seen[e]++) broken("a pair end missing or twice in the plan", k);
      if ((e % 2 ? c.j[k] : c.i[k]) != q) broken("a pair end under another disc", k);
    }
  // The disc pass's copy: each disc's ends in the same order in its lane of its block,
  // then pads to the block's even length.
  constexpr uint32_t kPer = sizeof(simd::EndForce) / sizeof(double);
  const uint32_t pad = uint32_t(2 * c.size()) * kPer;
  const size_t blocks = (n + 3) / 4;
  if (g.offset_start.size() != blocks + 1 || g.offsets.size() != g.offset_start[blocks])
    broken("the gather offsets' size", 0);
  for (size_t q = 0; q < 4 * blocks; ++q) {
    const uint32_t o = g.offset_start[q / 4], width = g.offset_start[q / 4 + 1] - o;
    const uint32_t len = q < n ? g.start[q + 1] - g.start[q] : 0;
    if (width % 8 || width / 4 < len) broken("a gather block's length", q);
    for (uint32_t t = 0; t < width / 4; ++t) {
      const uint32_t at = g.offsets[o + 4 * t + q % 4];
      if (at != (t < len ? g.adj[g.start[q] + t] * kPer : pad)) broken("a gather offset", q);
    }
  }
}

}  // namespace

void validate_pairs(const Model& m, bool rebuilt) { check_pairs_of(m, rebuilt); }

void validate_lists(const Model& m, const Scratch& s, bool rebuilt) {
  check_pairs_of(m, rebuilt);
  check_plan(m, s);
}

}  // namespace rockcut
