// rockcut: the force stages of one step.
#include "engine/forces.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>

#include "engine/parallel.hpp"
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

// One pass over the pair list. kBond selects the bond law at compile time;
// kViscous adds contact dashpots; kOneMat skips the material lookups of a
// one-material model. (MEM: ~20 doubles per contact; FLOPS: ~60)
template <int kBond, bool kViscous, bool kOneMat>
void contact_kernel(Model& m, Scratch& s, const MaterialTable& mt) {
  const ParticleState& p = m.p;
  ContactList& c = m.contacts;
  BondState& b = m.bonds;
  const double dt = m.dt, thick = m.params.sim.thickness;
  const double beta = m.params.sim.viscous_beta;
  const long nc = static_cast<long>(c.size());
  s.breaks.resize(omp_get_max_threads());
#pragma omp parallel if (nc > kParallelMinContacts)
  {
    std::vector<BreakEvent>& brk = s.breaks[omp_get_thread_num()];
    brk.clear();
#pragma omp for schedule(static)
    for (long k = 0; k < nc; ++k) {
      const uint32_t i = c.i[k], j = c.j[k];
      const double dx = p.x[j] - p.x[i], dy = p.y[j] - p.y[i];
      const double d2 = dx * dx + dy * dy, rsum = p.r[i] + p.r[j];
      const int bi = kBond ? c.bond[k] : -1;
      const bool bonded = kBond && bi >= 0 && b.intact[bi];
      if (!bonded && d2 >= rsum * rsum) {
        c.fn[k] = c.fs[k] = c.fx[k] = c.fy[k] = c.ti[k] = c.tj[k] = c.kn[k] = 0.0;
        continue;
      }
      const double d = std::sqrt(d2), inv_d = 1.0 / d;
      const double nx = dx * inv_d, ny = dy * inv_d, tx = -ny, ty = nx;
      const double overlap = rsum - d;
      const double ai = p.r[i] - 0.5 * overlap, aj = p.r[j] - 0.5 * overlap;
      const double dvx = p.vx[j] - p.vx[i], dvy = p.vy[j] - p.vy[i];
      const double vs = dvx * tx + dvy * ty - aj * p.w[j] - ai * p.w[i];
      const double dus = vs * dt;
      const uint16_t mi = kOneMat ? 0 : p.mat[i], mj = kOneMat ? 0 : p.mat[j];
      const size_t pm = kOneMat ? 0 : mi * mt.count + mj;
      const double kn = mt.kn_pair[pm], ks = mt.ks_pair[pm], mu = mt.mu_pair[pm];
      double fn = c.fn[k], fs = c.fs[k];
      double fbn = 0.0, fbs = 0.0, mb = 0.0, kstiff = kn;
      if (kBond == int(BondModel::kContact) && bonded) {
        double fnb, fsb;
        const int kind =
            kernels::contact_bond(kn, ks, mu, b.tn[bi], b.ts[bi], overlap, dus, fn, fs, fnb, fsb);
        if (kind != kernels::kIntact)
          brk.push_back({uint32_t(k), kind, kernels::spring_energy(kn, ks, fnb, fsb)});
      } else {
        if (overlap > 0.0) {
          kernels::linear_contact(kn, ks, mu, overlap, dus, fn, fs);
        } else {
          fn = fs = 0.0;
          kstiff = 0.0;
        }
        if (kBond == int(BondModel::kParallel) && bonded) {
          const auto g = kernels::parallel_bond_geom(mt.pb_lambda[mi], p.r[i], p.r[j], thick);
          const double kbn = std::min(mt.pb_kn[mi], mt.pb_kn[mj]);
          const double kbs = std::min(mt.pb_ks[mi], mt.pb_ks[mj]);
          fbn = b.pb_fn[bi], fbs = b.pb_fs[bi], mb = b.pb_m[bi];
          const double dun = -(dvx * nx + dvy * ny) * dt;
          const int kind = kernels::parallel_bond(g, kbn, kbs, b.tn[bi], b.ts[bi], dun, dus,
                                                  (p.w[j] - p.w[i]) * dt, fbn, fbs, mb);
          kstiff += kbn * g.area;
          if (kind != kernels::kIntact) {
            brk.push_back(
                {uint32_t(k), kind, kernels::parallel_bond_energy(g, kbn, kbs, fbn, fbs, mb)});
            fbn = fbs = mb = 0.0;
          }
          b.pb_fn[bi] = fbn;
          b.pb_fs[bi] = fbs;
          b.pb_m[bi] = mb;
        }
      }
      c.fn[k] = fn;
      c.fs[k] = fs;
      double ftn = fn + fbn, fts = fs + fbs;
      if (kViscous) {
        const double meff = 1.0 / (p.inv_m[i] + p.inv_m[j]);
        ftn -= 2.0 * beta * std::sqrt(meff * kn) * (dvx * nx + dvy * ny);
        fts -= 2.0 * beta * std::sqrt(meff * ks) * vs;
      }
      c.fx[k] = ftn * nx + fts * tx;
      c.fy[k] = ftn * ny + fts * ty;
      c.ti[k] = -ai * fts - mb;
      c.tj[k] = -aj * fts + mb;
      c.kn[k] = kstiff;
    }
  }
}

template <int kBond>
void contact_dispatch_viscous(Model& m, Scratch& s, const MaterialTable& mt, bool viscous) {
  const bool one = mt.count == 1;
  if (viscous)
    one ? contact_kernel<kBond, true, true>(m, s, mt)
        : contact_kernel<kBond, true, false>(m, s, mt);
  else
    one ? contact_kernel<kBond, false, true>(m, s, mt)
        : contact_kernel<kBond, false, false>(m, s, mt);
}

}  // namespace

void contact_forces(Model& m, Scratch& s, const StepPlan& plan, const MaterialTable& mt) {
  const bool visc = plan.damping == DampingKind::kViscous && m.params.sim.viscous_beta > 0.0;
  switch (plan.bonds) {
    case BondModel::kNone:
      contact_dispatch_viscous<0>(m, s, mt, visc);
      break;
    case BondModel::kContact:
      contact_dispatch_viscous<1>(m, s, mt, visc);
      break;
    case BondModel::kParallel:
      contact_dispatch_viscous<2>(m, s, mt, visc);
      break;
  }
}

void record_breaks(Model& m, Scratch& s, const MaterialTable&) {
  const ParticleState& p = m.p;
  for (const auto& list : s.breaks)
    for (const BreakEvent& e : list) {
      const uint32_t k = e.contact, i = m.contacts.i[k], j = m.contacts.j[k];
      const int bi = m.contacts.bond[k];
      m.bonds.intact[bi] = 0;
      m.bonds.break_step[bi] = m.step;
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
      ev.type = e.kind == kernels::kTensileBreak ? CrackType::kTensile : CrackType::kShear;
      ev.i = i;
      ev.j = j;
      ev.energy = e.energy;
      ev.penetration = 0.0;  // a driver with a pick stamps it
      m.cracks.push_back(ev);
    }
}

void wall_forces(Model& m, Scratch& s, const MaterialTable& mt) {
  const ParticleState& p = m.p;
  WallSet& ws = m.walls;
  WallContactList& wc = m.wall_contacts;
  std::fill(ws.group_fx.begin(), ws.group_fx.end(), 0.0);
  std::fill(ws.group_fy.begin(), ws.group_fy.end(), 0.0);
  std::fill(ws.group_m.begin(), ws.group_m.end(), 0.0);
  // Serial and in (disc, wall) order: few contacts, and a fixed summation order.
  for (size_t q = 0; q < wc.size(); ++q) {
    const uint32_t k = wc.p[q];
    const Wall& wl = ws.walls[wc.w[q]];
    const kernels::Closest cl =
        wl.shape == WallShape::kSegment
            ? kernels::closest_on_segment(p.x[k], p.y[k], wl.ax, wl.ay, wl.bx, wl.by)
            : kernels::closest_on_arc(p.x[k], p.y[k], wl.cx, wl.cy, wl.rho, wl.a0, wl.a1);
    const bool owned = cl.part == kernels::kInterior ||
                       (cl.part == kernels::kEndA ? s.own_a[wc.w[q]] : s.own_b[wc.w[q]]);
    if (!owned || cl.d2 >= p.r[k] * p.r[k]) {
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
    const uint16_t mi = p.mat[k];
    const double kn = series(mt.kn[mi], wl.kn), ks = series(mt.ks[mi], wl.ks);
    double fn = 0.0, fs = wc.fs[q];
    kernels::linear_contact(kn, ks, std::min(mt.mu[mi], wl.mu), overlap, vs * m.dt, fn, fs);
    wc.fn[q] = fn;
    wc.fs[q] = fs;
    const double fx = fn * nx + fs * tx, fy = fn * ny + fs * ty;
    s.wfx[k] += fx;
    s.wfy[k] += fy;
    s.wt[k] += -a * fs;
    const int g = wl.group;
    ws.group_fx[g] -= fx;
    ws.group_fy[g] -= fy;
    ws.group_m[g] -= (cx - ws.group_refx[g]) * fy - (cy - ws.group_refy[g]) * fx;
  }
}

}  // namespace rockcut
