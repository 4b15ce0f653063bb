// rockcut: the serial force stages of one step: bond breaks and walls.
#include "engine/forces.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "engine/fields.hpp"
#include "kernels/contact_laws.hpp"
#include "kernels/wall_geometry.hpp"

namespace rockcut {

using kernels::series;

StepPlan plan_for(const Model& m) {
  StepPlan plan;
  plan.bonds = m.bonds.size() > 0 ? m.bonds.model : BondModel::kNone;
  plan.walls = !m.walls.empty();
  plan.gravity = m.params.sim.gx != 0.0 || m.params.sim.gy != 0.0;
  plan.damping = m.params.sim.damping;
  if (plan.damping == DampingKind::kLocal && m.params.sim.local_damping == 0.0)
    plan.damping = DampingKind::kNone;
  plan.viscous = plan.damping == DampingKind::kViscous && m.params.sim.viscous_beta > 0.0;
  plan.energy = m.params.sim.energy;
  return plan;
}

MaterialTable material_table(const Params& params) {
  MaterialTable t;
  for (const Material& mat : params.materials) {
    t.kn.push_back(mat.kn);
    t.ks.push_back(mat.ks);
    t.mu.push_back(mat.mu);
    t.pb_lambda.push_back(mat.pb_lambda);
    t.pb_kn.push_back(mat.pb_kn);
    t.pb_ks.push_back(mat.pb_ks);
  }
  t.count = params.materials.size();
  for (size_t a = 0; a < t.count; ++a)
    for (size_t b = 0; b < t.count; ++b) {
      t.kn_pair.push_back(series(t.kn[a], t.kn[b]));
      t.ks_pair.push_back(series(t.ks[a], t.ks[b]));
      t.mu_pair.push_back(std::min(t.mu[a], t.mu[b]));
    }
  return t;
}

namespace {

// The crack of the bond of pair k, broken this step.
CrackEvent crack_of(const Model& m, size_t k, int kind, double energy) {
  const ParticleState& p = m.p;
  const uint32_t i = m.contacts.i[k], j = m.contacts.j[k];
  const double dx = p.x[j] - p.x[i], dy = p.y[j] - p.y[i], d = std::hypot(dx, dy);
  const double overlap = p.r[i] + p.r[j] - d;
  const double ai = p.r[i] - 0.5 * overlap;
  CrackEvent ev;
  ev.step = m.step;
  ev.time = m.time;
  ev.x = p.x[i] + ai * dx / d;
  ev.y = p.y[i] + ai * dy / d;
  ev.angle = std::atan2(dy, dx) + 0.5 * M_PI;
  ev.length = p.r[i] + p.r[j];
  ev.type = kind == kernels::kTensileBreak ? CrackType::kTensile : CrackType::kShear;
  ev.i = i;
  ev.j = j;
  ev.energy = energy;
  ev.penetration = 0.0;  // a driver with a pick stamps it
  return ev;
}

// A broken contact bond's forces after the break, from those at the break (the kernel
// kept them): as kernels::contact_bond. Returns the crack's energy (PFC's: the springs'
// energy at the break) and adds what the break let go to *released.
double settle_contact_bond(Model& m, size_t k, int kind, double kn, double ks, double mu,
                           double* released) {
  ContactList& c = m.contacts;
  const ParticleState& p = m.p;
  const double fnb = c.fn[k], fsb = c.fs[k];
  const double crack = kernels::spring_energy(kn, ks, fnb, fsb);
  // The kernel's overlap, expression for expression.
  const uint32_t i = c.i[k], j = c.j[k];
  const double dx = p.x[j] - p.x[i], dy = p.y[j] - p.y[i];
  const double overlap = p.r[i] + p.r[j] - std::sqrt(dx * dx + dy * dy);
  const double lim = mu * fnb;
  const double slid = fsb > lim ? lim : (fsb < -lim ? -lim : fsb);
  const bool gone = kind == kernels::kTensileBreak || !(overlap > 0.0);
  c.fn[k] = gone ? 0.0 : fnb;
  c.fs[k] = gone ? 0.0 : slid;
  *released += crack - (gone ? 0.0 : kernels::spring_energy(kn, ks, fnb, slid));
  return crack;
}

}  // namespace

void record_breaks(Model& m, Scratch& s, const StepPlan& plan, const MaterialTable& mt) {
  ContactList& c = m.contacts;
  s.breaks.clear();
  // The kernels write a lane's kind only in a block where a bond broke: read and clear.
  for (uint32_t k = 0; k < c.bonded; ++k)
    if (s.broke[k]) {
      s.breaks.push_back({k, s.broke[k]});
      s.broke[k] = 0;
    }
  if (s.breaks.empty()) return;
  // The crack log in the order of the discs' ids, whatever the internal order.
  const std::vector<uint32_t>& id = m.p.id;
  std::sort(s.breaks.begin(), s.breaks.end(), [&](const BreakEvent& a, const BreakEvent& b) {
    const uint32_t ai = id[c.i[a.contact]], bi = id[c.i[b.contact]];
    return ai != bi ? ai < bi : id[c.j[a.contact]] < id[c.j[b.contact]];
  });
  double released = 0.0;
  for (const BreakEvent& e : s.breaks) {
    const size_t k = e.contact;
    const size_t pm = mt.pair(m.p.mat[c.i[k]], m.p.mat[c.j[k]]);
    double crack = 0.0;
    if (plan.bonds == BondModel::kContact) {
      crack = settle_contact_bond(m, k, e.kind, mt.kn_pair[pm], mt.ks_pair[pm], mt.mu_pair[pm],
                                  &released);
    } else {
      const kernels::ParallelBondConsts pc = parallel_bond_consts(m, mt, c.i[k], c.j[k]);
      crack = kernels::parallel_bond_energy(pc, c.pb_fn[k], c.pb_fs[k], c.pb_m[k]);
      released += crack;
      c.pb_fn[k] = c.pb_fs[k] = c.pb_m[k] = 0.0;
    }
    m.bonds.intact[c.bond[k]] = 0;
    m.bonds.break_step[c.bond[k]] = m.step;
    m.cracks.push_back(crack_of(m, k, e.kind, crack));
    // Dead until the next rebuild moves the pair to the unbonded list: its lane runs the
    // unbonded law from the next step on (no re-plan on a step that broke bonds).
    s.law.tn[k] = s.law.ts[k] = std::numeric_limits<double>::quiet_NaN();
  }
  if (plan.energy) m.energy.bond_break += released;
}

// Dashpots on a disc-wall contact as between two discs, the wall of infinite mass (m_eff
// the disc's): adds them to the normal and shear force; returns the energy they take [J].
static double wall_dashpot(double meff, double beta, double kn, double ks, double vn, double vs,
                           double dt, double& ftn, double& fts) {
  const double cn = 2.0 * beta * std::sqrt(meff * kn), cs = 2.0 * beta * std::sqrt(meff * ks);
  ftn -= cn * vn;
  fts -= cs * vs;
  return (cn * vn * vn + cs * vs * vs) * dt;
}

void wall_forces(Model& m, Scratch& s, const StepPlan& plan, const MaterialTable& mt) {
  const ParticleState& p = m.p;
  WallSet& ws = m.walls;
  WallContactList& wc = m.wall_contacts;
  std::fill(ws.group_fx.begin(), ws.group_fx.end(), 0.0);
  std::fill(ws.group_fy.begin(), ws.group_fy.end(), 0.0);
  std::fill(ws.group_m.begin(), ws.group_m.end(), 0.0);
  double work = 0.0, friction = 0.0, viscous = 0.0;
  // Serial and in (disc id, wall) order: few contacts, and a fixed summation order.
  for (size_t q = 0; q < wc.size(); ++q) {
    const uint32_t k = wc.p[q];
    const Wall& wl = ws.walls[wc.w[q]];
    const kernels::Closest cl =
        wl.shape == WallShape::kSegment
            ? kernels::closest_on_segment(p.x[k], p.y[k], wl.ax, wl.ay, wl.bx, wl.by)
            : kernels::closest_on_arc(p.x[k], p.y[k], wl.cx, wl.cy, wl.rho, wl.a0, wl.a1);
    const bool owned = cl.part == kernels::kInterior ||
                       (cl.part == kernels::kEndA ? s.own_a[wc.w[q]] : s.own_b[wc.w[q]]);
    const uint16_t mi = p.mat[k];
    const double kn = series(mt.kn[mi], wl.kn), ks = series(mt.ks[mi], wl.ks);
    if (!owned || cl.d2 >= p.r[k] * p.r[k]) {
      friction += 0.5 * wc.fs[q] * wc.fs[q] / ks;
      wc.fn[q] = wc.fs[q] = 0.0;
      continue;
    }
    const double d = std::sqrt(cl.d2);
    const double nx = d > 0.0 ? (p.x[k] - cl.qx) / d : 0.0,
                 ny = d > 0.0 ? (p.y[k] - cl.qy) / d : 1.0;
    const double tx = -ny, ty = nx, overlap = p.r[k] - d, a = p.r[k] - 0.5 * overlap;
    const double cx = p.x[k] - a * nx, cy = p.y[k] - a * ny;
    const double wvx = wl.vx - wl.omega * (cy - wl.py), wvy = wl.vy + wl.omega * (cx - wl.px);
    const double vs = (p.vx[k] - wvx) * tx + (p.vy[k] - wvy) * ty - a * p.w[k];
    const double mu = std::min(mt.mu[mi], wl.mu), fs_old = wc.fs[q];
    double fn = 0.0, fs = fs_old;
    kernels::linear_contact(kn, ks, mu, overlap, vs * m.dt, fn, fs);
    wc.fn[q] = fn;
    wc.fs[q] = fs;
    double ftn = fn, fts = fs;
    if (plan.viscous && p.inv_m[k] > 0.0) {
      const double vn = (p.vx[k] - wvx) * nx + (p.vy[k] - wvy) * ny;
      viscous +=
          wall_dashpot(1.0 / p.inv_m[k], m.params.sim.viscous_beta, kn, ks, vn, vs, m.dt, ftn, fts);
    }
    const double fx = ftn * nx + fts * tx, fy = ftn * ny + fts * ty;
    s.wfx[k] += fx;
    s.wfy[k] += fy;
    s.wt[k] += -a * fts;
    const int g = wl.group;
    ws.group_fx[g] -= fx;
    ws.group_fy[g] -= fy;
    ws.group_m[g] -= (cx - ws.group_refx[g]) * fy - (cy - ws.group_refy[g]) * fx;
    if (plan.energy) {
      work += (fx * wvx + fy * wvy) * m.dt;
      const double trial = fs_old - ks * (vs * m.dt);
      if (trial > mu * fn || trial < -mu * fn)
        friction += -0.5 * (fs_old + fs) * (vs * m.dt - (fs_old - fs) / ks);
    }
  }
  if (plan.energy) {
    m.energy.boundary_work += work;
    m.energy.friction += friction;
    m.energy.viscous += viscous;
  }
}

}  // namespace rockcut
