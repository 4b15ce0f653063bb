// rockcut: stability guard, energies and the state hash.
#include "engine/diagnostics.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>

#include "engine/energy.hpp"
#include "engine/forces.hpp"
#include "kernels/contact_laws.hpp"

namespace rockcut {
namespace {

std::string disc_text(const ParticleState& p, size_t q) {
  std::ostringstream o;
  o << "disc " << p.id[q] << " (index " << q << ") at (" << p.x[q] * 1e3 << ", " << p.y[q] * 1e3
    << ") mm, radius " << p.r[q] * 1e3 << " mm, velocity (" << p.vx[q] << ", " << p.vy[q]
    << ") m/s";
  return o.str();
}

}  // namespace

void check_stability(const Model& m_) {
  const ParticleState& p = m_.p;
  const double dt_ok = m_.params.sim.dt_safety * m_.dt_critical;
  // A step above the estimate is the likely cause; else the estimate itself was
  // not enough (a fast wall, a violent impact) and half the step is the suggestion.
  auto fail = [&](const std::string& what, double) {
    std::ostringstream o;
    const double suggest = m_.dt > dt_ok * (1.0 + 1e-9) ? dt_ok : 0.5 * m_.dt;
    o << "unstable at step " << m_.step << " (t = " << m_.time << " s): " << what << "; timestep "
      << m_.dt << " s, critical estimate " << m_.dt_critical
      << " s; a stable timestep would be at most " << suggest << " s";
    throw Unstable(o.str());
  };
  double vmax2 = 0.0;
  size_t qmax = 0;
  for (size_t q = 0; q < p.size(); ++q) {
    if (!std::isfinite(p.x[q]) || !std::isfinite(p.y[q]) || !std::isfinite(p.vx[q]) ||
        !std::isfinite(p.vy[q]) || !std::isfinite(p.w[q]))
      fail("non-finite state of " + disc_text(p, q), 2.0);
    const double v2 = p.vx[q] * p.vx[q] + p.vy[q] * p.vy[q];
    if (v2 > vmax2) vmax2 = v2, qmax = q;
  }
  // A disc that crosses half the skin in one step can miss a contact.
  if (std::sqrt(vmax2) * m_.dt > 0.5 * m_.skin)
    fail("runaway " + disc_text(p, qmax) + " moves more than half the neighbour skin per step",
         std::sqrt(vmax2) * m_.dt / (0.5 * m_.skin));
  const ContactList& c = m_.contacts;
  for (size_t k = 0; k < c.size(); ++k) {
    if (!c.active(k)) continue;
    const uint32_t i = c.i[k], j = c.j[k];
    const double d = std::hypot(p.x[j] - p.x[i], p.y[j] - p.y[i]);
    const double overlap = p.r[i] + p.r[j] - d, rmin = std::min(p.r[i], p.r[j]);
    if (overlap > m_.params.sim.guard_overlap * rmin) {
      std::ostringstream o;
      o << "overlap " << overlap * 1e3 << " mm (" << 100.0 * overlap / rmin
        << "% of the smaller radius) between " << disc_text(p, i) << " and disc " << p.id[j];
      fail(o.str(), overlap / (m_.params.sim.guard_overlap * rmin));
    }
  }
}

std::vector<size_t> id_order(const ParticleState& p) {
  std::vector<size_t> order(p.size());
  for (size_t q = 0; q < order.size(); ++q) order[q] = q;
  if (!std::is_sorted(p.id.begin(), p.id.end()))
    std::sort(order.begin(), order.end(), [&p](size_t a, size_t b) { return p.id[a] < p.id[b]; });
  return order;
}

double kinetic_energy(const ParticleState& p) {
  double e = 0.0;
  for (size_t q : id_order(p))
    e += 0.5 * p.m[q] * (p.vx[q] * p.vx[q] + p.vy[q] * p.vy[q]) +
         0.5 * p.inertia[q] * p.w[q] * p.w[q];
  return e;
}

std::vector<size_t> pair_order(const Model& m) {
  const ContactList& c = m.contacts;
  const std::vector<uint32_t>& id = m.p.id;
  std::vector<size_t> order(c.size());
  for (size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return id[c.i[a]] != id[c.i[b]] ? id[c.i[a]] < id[c.i[b]] : id[c.j[a]] < id[c.j[b]];
  });
  return order;
}

double strain_energy(const Model& m) {
  const ParticleState& p = m.p;
  const ContactList& c = m.contacts;
  const MaterialTable mt = material_table(m.params);
  double e = 0.0;
  for (size_t k : pair_order(m)) {
    if (!c.active(k)) continue;
    const size_t pm = mt.pair(p.mat[c.i[k]], p.mat[c.j[k]]);
    e += kernels::spring_energy(mt.kn_pair[pm], mt.ks_pair[pm], c.fn[k], c.fs[k]);
    if (m.bonds.model == BondModel::kParallel && holds_bond(c, m.bonds, k))
      e += kernels::parallel_bond_energy(parallel_bond_consts(m, mt, c.i[k], c.j[k]), c.pb_fn[k],
                                         c.pb_fs[k], c.pb_m[k]);
  }
  for (size_t q = 0; q < m.wall_contacts.size(); ++q) {
    if (m.wall_contacts.fn[q] <= 0.0) continue;
    const Wall& w = m.walls.walls[m.wall_contacts.w[q]];
    const uint16_t mi = p.mat[m.wall_contacts.p[q]];
    e += kernels::spring_energy(kernels::series(mt.kn[mi], w.kn), kernels::series(mt.ks[mi], w.ks),
                                m.wall_contacts.fn[q], m.wall_contacts.fs[q]);
  }
  return e;
}

std::vector<PairForce> pair_forces(const Model& m) {
  const ContactList& c = m.contacts;
  const std::vector<uint32_t>& id = m.p.id;
  std::vector<PairForce> out;
  for (size_t k = 0; k < c.size(); ++k) {
    const bool bonded = holds_bond(c, m.bonds, k);
    if (!bonded && c.fn[k] == 0.0 && c.fs[k] == 0.0) continue;
    uint32_t lo = id[c.i[k]], hi = id[c.j[k]];
    if (lo > hi) std::swap(lo, hi);
    out.push_back({lo, hi, c.fn[k], c.fs[k], bonded});
  }
  std::sort(out.begin(), out.end(), [](const PairForce& a, const PairForce& b) {
    return a.lo != b.lo ? a.lo < b.lo : a.hi < b.hi;
  });
  return out;
}

uint64_t state_hash(const Model& m) {
  // FNV-1a over the raw bits, discs in id order, pairs in (lo, hi) order.
  uint64_t h = 1469598103934665603ull;
  auto word = [&h](uint64_t b) {
    for (int s = 0; s < 64; s += 8) {
      h ^= (b >> s) & 0xff;
      h *= 1099511628211ull;
    }
  };
  auto num = [&word](double d) {
    uint64_t b;
    std::memcpy(&b, &d, sizeof b);
    word(b);
  };
  const ParticleState& p = m.p;
  for (size_t q : id_order(p)) {
    word(p.id[q]);
    for (double v : {p.x[q], p.y[q], p.vx[q], p.vy[q], p.w[q]}) num(v);
  }
  for (const PairForce& f : pair_forces(m)) {
    word((uint64_t(f.lo) << 32) | f.hi);
    num(f.fn);
    num(f.fs);
    word(f.bonded);
  }
  // Parallel-bond forces by the bond's disc ids (a broken bond carries none).
  const ContactList& c = m.contacts;
  std::vector<size_t> entry(m.bonds.size(), SIZE_MAX);
  for (size_t k = 0; k < c.bonded; ++k)
    if (holds_bond(c, m.bonds, k)) entry[c.bond[k]] = k;
  auto pb = [&](const std::vector<double>& v, size_t b) {
    return entry[b] == SIZE_MAX ? 0.0 : v[entry[b]];
  };
  std::vector<std::pair<uint64_t, size_t>> bonds;
  for (size_t b = 0; b < m.bonds.size(); ++b) {
    uint32_t lo = p.id[m.bonds.i[b]], hi = p.id[m.bonds.j[b]];
    if (lo > hi) std::swap(lo, hi);
    bonds.push_back({(uint64_t(lo) << 32) | hi, b});
  }
  std::sort(bonds.begin(), bonds.end());
  for (const auto& [key, b] : bonds) {
    word(key);
    word(m.bonds.intact[b]);
    num(pb(c.pb_fn, b));
    num(pb(c.pb_fs, b));
    num(pb(c.pb_m, b));
  }
  for (const CrackEvent& e : m.cracks) {
    word(uint64_t(e.step));
    const uint32_t a = e.i < p.size() ? p.id[e.i] : e.i, b = e.j < p.size() ? p.id[e.j] : e.j;
    word((uint64_t(std::min(a, b)) << 32) | std::max(a, b));
    word(uint64_t(e.type));
    num(e.energy);
  }
  return h;
}

}  // namespace rockcut
