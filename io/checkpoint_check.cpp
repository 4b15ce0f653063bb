// rockcut: structural checks of a Model read back from a checkpoint. The checksum guards
// against accidents; these guard against a file that is consistent but wrong (crafted,
// or written by a faulty build): every index in range, every array of its length, every
// value finite, before the engine dereferences any of it.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <unordered_set>
#include <vector>

#include "io/checkpoint.hpp"

namespace rockcut {

namespace {

// Collects the name of the file and the section for messages.
class Check {
 public:
  Check(const std::string& what) : what_(what) {}
  void section(const char* s) { section_ = s; }
  [[noreturn]] void fail(const std::string& field, const std::string& why) const {
    throw std::runtime_error("checkpoint '" + what_ + "': section " + section_ + ", field " +
                             field + ": " + why);
  }
  template <class T>
  void length(const char* field, const std::vector<T>& v, size_t n, const char* of) const {
    if (v.size() != n)
      fail(field,
           "holds " + std::to_string(v.size()) + " entries for " + std::to_string(n) + " " + of);
  }
  // Every entry finite and within [lo, hi].
  void values(const char* field, const std::vector<double>& v, double lo = -HUGE_VAL,
              double hi = HUGE_VAL) const {
    for (size_t k = 0; k < v.size(); ++k) value(field, k, v[k], lo, hi);
  }
  void value(const std::string& field, size_t k, double x, double lo = -HUGE_VAL,
             double hi = HUGE_VAL) const {
    if (std::isfinite(x) && x >= lo && x <= hi) return;
    std::ostringstream o;
    o.precision(17);
    o << "[" << k << "] = " << x;
    std::ostringstream why;
    why << (std::isfinite(x) ? "out of range" : "not a finite number");
    if (std::isfinite(lo) || std::isfinite(hi)) why << " [" << lo << ", " << hi << "]";
    fail(field + o.str(), why.str());
  }
  template <class T>
  void index(const char* field, const std::vector<T>& v, uint64_t bound, const char* of) const {
    for (size_t k = 0; k < v.size(); ++k)
      if (static_cast<uint64_t>(v[k]) >= bound)
        fail(std::string(field) + "[" + std::to_string(k) + "] = " + std::to_string(v[k]),
             "index past the " + std::to_string(bound) + " " + of);
  }

 private:
  std::string what_;
  const char* section_ = "params";
};

void check_params(Check& c, const Params& prm, size_t discs) {
  c.section("params");
  const SimParams& s = prm.sim;
  c.value("sim.thickness", 0, s.thickness, 1e-300);
  if (static_cast<unsigned>(s.damping) > static_cast<unsigned>(DampingKind::kNone))
    c.fail("sim.damping", "unknown damping kind " + std::to_string(int(s.damping)));
  c.value("sim.local_damping", 0, s.local_damping, 0.0, 1.0);
  c.value("sim.viscous_beta", 0, s.viscous_beta, 0.0);
  c.value("sim.gx", 0, s.gx);
  c.value("sim.gy", 0, s.gy);
  c.value("sim.dt_safety", 0, s.dt_safety, 1e-300);
  c.value("sim.dt_user", 0, s.dt_user, 0.0);
  c.value("sim.skin_fraction", 0, s.skin_fraction, 1e-300);
  c.value("sim.guard_overlap", 0, s.guard_overlap, 1e-300);
  if (s.dt_every < 0) c.fail("sim.dt_every", std::to_string(s.dt_every) + " is negative");
  if (s.guard_every < 0) c.fail("sim.guard_every", std::to_string(s.guard_every) + " is negative");
  if (discs > 0 && prm.materials.empty())
    c.fail("materials", "none, for " + std::to_string(discs) + " discs");
  for (size_t k = 0; k < prm.materials.size(); ++k) {
    const Material& m = prm.materials[k];
    const std::string f = "materials[" + std::to_string(k) + "].";
    c.value(f + "density", 0, m.density, 1e-300);
    c.value(f + "kn", 0, m.kn, 0.0);
    c.value(f + "ks", 0, m.ks, 0.0);
    c.value(f + "mu", 0, m.mu, 0.0);
    if (static_cast<unsigned>(m.bond) > static_cast<unsigned>(BondModel::kParallel))
      c.fail(f + "bond", "unknown bond model " + std::to_string(int(m.bond)));
    for (double v : {m.tn_mean, m.tn_std, m.ts_mean, m.ts_std, m.pb_lambda, m.pb_kn, m.pb_ks,
                     m.pb_tn_mean, m.pb_tn_std, m.pb_ts_mean, m.pb_ts_std})
      c.value(f + "strengths and parallel-bond parameters", 0, v, 0.0);
  }
}

// Every field of a container of n entries: its length, and finite values where it holds
// numbers (the containers declare their fields once, engine/state.hpp).
template <class C>
void lengths_and_values(Check& c, const C& box, size_t n, const char* of) {
  box.for_each_field([&](const char* name, const auto& v) {
    c.length(name, v, n, of);
    using T = typename std::decay_t<decltype(v)>::value_type;
    if constexpr (std::is_floating_point_v<T>)
      for (size_t k = 0; k < v.size(); ++k) c.value(name, k, v[k]);
  });
}

void check_particles(Check& c, const ParticleState& p, size_t materials) {
  c.section("particles");
  const size_t n = p.x.size();
  lengths_and_values(c, p, n, "discs (the length of x)");
  for (size_t k = 0; k < n; ++k) {
    c.value("r", k, p.r[k], 1e-300);
    for (const auto* v : {&p.inv_m, &p.inv_i, &p.m, &p.inertia}) {
      const double x = (*v)[k];
      if (x < 0) c.value("inv_m, inv_i, m and inertia", k, x, 0.0);
    }
  }
  c.index("mat", p.mat, materials, "materials");
  c.index("fix", p.fix, kFixAll + 1, "fixity flags (0..7)");
  std::unordered_set<uint32_t> ids(n);
  for (size_t k = 0; k < n; ++k)
    if (!ids.insert(p.id[k]).second)
      c.fail("id[" + std::to_string(k) + "] = " + std::to_string(p.id[k]),
             "a second disc with this id");
}

// Discs a, b of a pair or bond: in range (checked before) and a the one of lower id.
void oriented(Check& c, const std::vector<uint32_t>& id, uint32_t a, uint32_t b, size_t k) {
  if (id[a] >= id[b])
    c.fail("i[" + std::to_string(k) + "], j[" + std::to_string(k) + "]",
           "i must be the disc of the lower id; found ids " + std::to_string(id[a]) + ", " +
               std::to_string(id[b]));
}

void check_bonds(Check& c, const BondState& b, const ParticleState& p) {
  c.section("bonds");
  const size_t nb = b.i.size();
  lengths_and_values(c, b, nb, "bonds (the length of i)");
  c.index("i", b.i, p.size(), "discs");
  c.index("j", b.j, p.size(), "discs");
  for (size_t k = 0; k < nb; ++k) oriented(c, p.id, b.i[k], b.j[k], k);
  c.values("tn", b.tn, 0.0);
  c.values("ts", b.ts, 0.0);
  c.index("intact", b.intact, 2, "values 0 and 1");
  for (size_t k = 0; k < nb; ++k)
    if (b.break_step[k] < -1)
      c.fail("break_step[" + std::to_string(k) + "]",
             std::to_string(b.break_step[k]) + " is below -1");
  if (static_cast<unsigned>(b.model) > static_cast<unsigned>(BondModel::kParallel))
    c.fail("model", "unknown bond model " + std::to_string(int(b.model)));
}

uint64_t key(uint32_t a, uint32_t b) { return (uint64_t(a) << 32) | b; }

// Each pair's bond: -1 or a bond of the same discs, no bond twice, every intact one listed.
void check_pair_bonds(Check& c, const ContactList& cl, const BondState& b) {
  std::vector<char> used(b.size(), 0);
  for (size_t k = 0; k < cl.size(); ++k) {
    const int32_t q = cl.bond[k];
    if (q == -1) continue;
    const std::string f = "bond[" + std::to_string(k) + "] = " + std::to_string(q);
    if (q < 0 || static_cast<size_t>(q) >= b.size())
      c.fail(f, "neither -1 nor one of the " + std::to_string(b.size()) + " bonds");
    if (b.i[q] != cl.i[k] || b.j[q] != cl.j[k])
      c.fail(f, "the bond joins other discs than the pair");
    if (used[q]++) c.fail(f, "a second pair with this bond");
  }
  for (size_t q = 0; q < b.size(); ++q)
    if (b.intact[q] && !used[q])
      c.fail("bond", "intact bond " + std::to_string(q) + " has no pair in the contact list");
}

void check_contacts(Check& c, const ContactList& cl, const BondState& b, const ParticleState& p) {
  c.section("contacts");
  const size_t nc = cl.i.size();
  lengths_and_values(c, cl, nc, "pairs (the length of i)");
  if (cl.bonded > nc)
    c.fail("bonded", std::to_string(cl.bonded) + " is past the " + std::to_string(nc) + " pairs");
  c.index("i", cl.i, p.size(), "discs");
  c.index("j", cl.j, p.size(), "discs");
  c.index("state", cl.state, 4, "pair state bits (0..3)");
  for (size_t k = 0; k < nc; ++k) {
    oriented(c, p.id, cl.i[k], cl.j[k], k);
    // Both lists, the bond list [0, bonded) and the rest, sorted without repeats.
    if (k > 0 && k != cl.bonded && key(cl.i[k - 1], cl.j[k - 1]) >= key(cl.i[k], cl.j[k]))
      c.fail("i, j at pair " + std::to_string(k), "pairs are not sorted by (i, j) without repeats");
  }
  check_pair_bonds(c, cl, b);
}

void check_walls(Check& c, const WallSet& ws) {
  c.section("walls");
  const size_t g = ws.group_names.size();
  for (size_t k = 0; k < ws.walls.size(); ++k) {
    const Wall& w = ws.walls[k];
    const std::string f = "walls[" + std::to_string(k) + "].";
    if (w.shape != WallShape::kSegment && w.shape != WallShape::kArc)
      c.fail(f + "shape", "unknown wall shape " + std::to_string(int(w.shape)));
    if (w.group < 0 || static_cast<size_t>(w.group) >= g)
      c.fail(f + "group",
             std::to_string(w.group) + " is not one of the " + std::to_string(g) + " groups");
    for (double v :
         {w.ax, w.ay, w.bx, w.by, w.cx, w.cy, w.a0, w.a1, w.vx, w.vy, w.omega, w.px, w.py})
      c.value(f + "geometry and motion", 0, v);
    for (double v : {w.rho, w.kn, w.ks, w.mu}) c.value(f + "rho, kn, ks and mu", 0, v, 0.0);
  }
  for (const auto* v : {&ws.group_fx, &ws.group_fy, &ws.group_m, &ws.group_refx, &ws.group_refy}) {
    c.length("group_fx, group_fy, group_m, group_refx and group_refy", *v, g, "wall groups");
    c.values("group sums and reference points", *v);
  }
}

void check_run(Check& c, const Model& m) {
  c.section("run");
  const size_t n = m.p.size();
  const WallContactList& wc = m.wall_contacts;
  c.length("wall_contacts.w", wc.w, wc.p.size(), "disc-wall pairs (the length of p)");
  c.length("wall_contacts.fn", wc.fn, wc.p.size(), "disc-wall pairs (the length of p)");
  c.length("wall_contacts.fs", wc.fs, wc.p.size(), "disc-wall pairs (the length of p)");
  c.index("wall_contacts.p", wc.p, n, "discs");
  c.index("wall_contacts.w", wc.w, m.walls.walls.size(), "walls");
  for (size_t k = 1; k < wc.p.size(); ++k)
    if (key(m.p.id[wc.p[k - 1]], wc.w[k - 1]) >= key(m.p.id[wc.p[k]], wc.w[k]))
      c.fail("wall_contacts at pair " + std::to_string(k),
             "not sorted by (disc, wall) without repeats");
  c.values("wall_contacts.fn", wc.fn);
  c.values("wall_contacts.fs", wc.fs);
  for (size_t k = 0; k < m.cracks.size(); ++k) {
    const CrackEvent& e = m.cracks[k];
    const std::string f = "cracks[" + std::to_string(k) + "].";
    if (e.i >= n || e.j >= n)
      c.fail(f + "i, j", std::to_string(e.i) + ", " + std::to_string(e.j) + ": past the " +
                             std::to_string(n) + " discs");
    if (e.type != CrackType::kTensile && e.type != CrackType::kShear)
      c.fail(f + "type", "unknown crack type " + std::to_string(int(e.type)));
    if (e.step < 0 || e.step > m.step)
      c.fail(f + "step", std::to_string(e.step) + " is not in [0, step]");
    for (double v : {e.time, e.x, e.y, e.angle, e.length, e.energy, e.penetration})
      c.value(f + "values", 0, v);
  }
  if (m.step < 0) c.fail("step", std::to_string(m.step) + " is negative");
  c.value("time", 0, m.time, 0.0);
  c.value("dt", 0, m.dt, 0.0);
  c.value("dt_critical", 0, m.dt_critical, 0.0);
  c.value("wall_travel", 0, m.wall_travel, 0.0);
  c.value("skin", 0, m.skin, 0.0);
  if (!m.need_rebuild) {
    c.length("x_ref", m.x_ref, n, "discs (no rebuild pending)");
    c.length("y_ref", m.y_ref, n, "discs (no rebuild pending)");
  }
  c.values("x_ref", m.x_ref);
  c.values("y_ref", m.y_ref);
}

}  // namespace

void check_model(const Model& m, const std::string& what) {
  Check c(what);
  check_params(c, m.params, m.p.x.size());
  check_particles(c, m.p, m.params.materials.size());
  check_bonds(c, m.bonds, m.p);
  check_contacts(c, m.contacts, m.bonds, m.p);
  check_walls(c, m.walls);
  check_run(c, m);
}

}  // namespace rockcut
