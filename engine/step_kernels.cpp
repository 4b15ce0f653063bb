// rockcut: the hot loops of a step (see step_kernels.hpp). This file is compiled once per
// instruction set into namespace rockcut::simd::ROCKCUT_SIMD_NS; each loop is written
// branch-free over restrict pointers so that `#pragma omp simd` turns it into vector code
// (gathers for the two discs of a pair, masks and selects for contact, slip and breaks).
// The expressions are those of kernels/contact_laws.hpp, operand for operand, so every
// ISA and the scalar reference give the same bits.
#include "engine/step_kernels.hpp"

#include <cmath>
#include <cstdint>

#include "engine/contacts.hpp"
#include "engine/state.hpp"
#include "kernels/contact_laws.hpp"
#include "kernels/motion.hpp"

#ifndef ROCKCUT_SIMD_NS
#error "compile with -DROCKCUT_SIMD_NS=<isa>"
#endif

namespace rockcut::simd::ROCKCUT_SIMD_NS {
namespace {

using kernels::kIntact;

// The geometry of pair k shared by every law: normal, overlap, contact arms, relative
// velocity along t at the contact point. (MEM: 12 gathered doubles; FLOPS: ~25)
struct PairGeom {
  double nx, ny, overlap, ai, aj, dvx, dvy, vs, d2, rsum;
};

inline PairGeom geom(const DiscArrays& d, uint32_t i, uint32_t j) {
  PairGeom g;
  const double dx = d.x[j] - d.x[i], dy = d.y[j] - d.y[i];
  g.d2 = dx * dx + dy * dy;
  g.rsum = d.r[i] + d.r[j];
  const double dd = std::sqrt(g.d2), inv_d = 1.0 / dd;
  g.nx = dx * inv_d;
  g.ny = dy * inv_d;
  g.overlap = g.rsum - dd;
  g.ai = d.r[i] - 0.5 * g.overlap;
  g.aj = d.r[j] - 0.5 * g.overlap;
  g.dvx = d.vx[j] - d.vx[i];
  g.dvy = d.vy[j] - d.vy[i];
  // t = (-ny, nx)
  g.vs = g.dvx * -g.ny + g.dvy * g.nx - g.aj * d.w[j] - g.ai * d.w[i];
  return g;
}

// Energy a linear contact's shear spring loses this step [J]: where the trial force
// fs_old - ks dus passed the Coulomb limit, the slip (the displacement the spring did not
// take) at the mean force; where the pair stopped touching, the spring's energy.
inline double friction_work(double fs_old, double fs, double ks, double lim, double dus,
                            bool touch) {
  const double trial = fs_old - ks * dus;
  const bool slipped = (trial > lim) | (trial < -lim);
  const double slip = dus - (fs_old - fs) / ks;
  const double slid = -0.5 * (fs_old + fs) * slip, let_go = 0.5 * fs_old * fs_old / ks;
  return touch ? (slipped ? slid : 0.0) : let_go;
}

// Unbonded pairs: linear contact with Coulomb slip where they overlap, nothing where
// they do not. (MEM: 2 indices, 12 gathers, 2 loads, 7 stores; FLOPS: ~40)
template <bool kOneMat, bool kViscous, bool kEnergy>
size_t contact_loop(const DiscArrays& d, const PairArrays& p, const PairLaw& law,
                    const PairEnergy& en, size_t begin, size_t end) {
  const uint32_t* __restrict I = p.i;
  const uint32_t* __restrict J = p.j;
  double* __restrict FN = p.fn;
  double* __restrict FS = p.fs;
  double* __restrict FX = p.fx;
  double* __restrict FY = p.fy;
  double* __restrict TI = p.ti;
  double* __restrict TJ = p.tj;
  uint8_t* __restrict ST = p.state;
  double* __restrict EF = en.friction;
  double* __restrict EV = en.viscous;
  const double dt = law.dt;
#pragma omp simd
  for (size_t k = begin; k < end; ++k) {
    const PairGeom g = geom(d, I[k], J[k]);
    const double kn = kOneMat ? law.kn : law.kn_k[k];
    const double ks = kOneMat ? law.ks : law.ks_k[k];
    const double mu = kOneMat ? law.mu : law.mu_k[k];
    const bool near = g.d2 < g.rsum * g.rsum;
    const bool touch = near & (g.overlap > 0.0);  // & evaluates both: lane masks
    const double fs_old = FS[k];
    double fn = 0.0, fs = fs_old;
    kernels::linear_contact(kn, ks, mu, g.overlap, g.vs * dt, fn, fs);
    fn = touch ? fn : 0.0;
    fs = touch ? fs : 0.0;
    double ftn = fn + 0.0, fts = fs + 0.0;
    const double vn = g.dvx * g.nx + g.dvy * g.ny;
    if (kViscous) {
      ftn -= law.cn[k] * vn;
      fts -= law.cs[k] * g.vs;
    }
    const double fx = ftn * g.nx + fts * -g.ny, fy = ftn * g.ny + fts * g.nx;
    const double ti = -g.ai * fts, tj = -g.aj * fts + 0.0;
    FN[k] = near ? fn : 0.0;
    FS[k] = near ? fs : 0.0;
    FX[k] = near ? fx : 0.0;
    FY[k] = near ? fy : 0.0;
    TI[k] = near ? ti : 0.0;
    TJ[k] = near ? tj : 0.0;
    ST[k] = touch ? uint8_t(kPairTouching) : uint8_t(kPairIdle);
    if (kEnergy) {
      EF[k] = friction_work(fs_old, fs, ks, mu * fn, g.vs * dt, touch);
      const double dash = kViscous ? (law.cn[k] * vn * vn + law.cs[k] * g.vs * g.vs) * dt : 0.0;
      if (kViscous) EV[k] = near ? dash : 0.0;
    }
  }
  return 0;
}

// Contact bonds: tension carried, no slip; breaks flagged. A broken lane keeps its
// forces at the break in fn, fs (for the released energy); the serial pass after the
// loop (engine/forces.cpp) then stores the forces after the break.
template <bool kOneMat, bool kViscous, bool kEnergy>
size_t contact_bond_loop(const DiscArrays& d, const PairArrays& p, const PairLaw& law,
                         const PairEnergy& en, size_t begin, size_t end) {
  const uint32_t* __restrict I = p.i;
  const uint32_t* __restrict J = p.j;
  double* __restrict FN = p.fn;
  double* __restrict FS = p.fs;
  double* __restrict FX = p.fx;
  double* __restrict FY = p.fy;
  double* __restrict TI = p.ti;
  double* __restrict TJ = p.tj;
  uint8_t* __restrict ST = p.state;
  uint8_t* __restrict BR = p.broke;
  const double* __restrict TN = law.tn;
  const double* __restrict TS = law.ts;
  double* __restrict EV = en.viscous;
  const double dt = law.dt;
  size_t broken = 0;
#pragma omp simd reduction(+ : broken)
  for (size_t k = begin; k < end; ++k) {
    const PairGeom g = geom(d, I[k], J[k]);
    const double kn = kOneMat ? law.kn : law.kn_k[k];
    const double ks = kOneMat ? law.ks : law.ks_k[k];
    const double mu = kOneMat ? law.mu : law.mu_k[k];
    double fn = FN[k], fs = FS[k], fnb, fsb;
    const int kind =
        kernels::contact_bond(kn, ks, mu, TN[k], TS[k], g.overlap, g.vs * dt, fn, fs, fnb, fsb);
    double ftn = fn + 0.0, fts = fs + 0.0;
    const double vn = g.dvx * g.nx + g.dvy * g.ny;
    if (kViscous) {
      ftn -= law.cn[k] * vn;
      fts -= law.cs[k] * g.vs;
    }
    const bool held = kind == kIntact;
    FN[k] = held ? fn : fnb;
    FS[k] = held ? fs : fsb;
    FX[k] = ftn * g.nx + fts * -g.ny;
    FY[k] = ftn * g.ny + fts * g.nx;
    TI[k] = -g.ai * fts;
    TJ[k] = -g.aj * fts + 0.0;
    ST[k] = uint8_t(kPairTouching);
    BR[k] = uint8_t(kind);
    broken += held ? 0 : 1;
    if (kEnergy && kViscous) EV[k] = (law.cn[k] * vn * vn + law.cs[k] * g.vs * g.vs) * dt;
  }
  return broken;
}

// Parallel bonds: the linear contact (with slip) where the discs overlap, plus the
// cement's force and moment. A broken lane keeps the cement's forces at the break.
template <bool kOneMat, bool kViscous, bool kEnergy>
size_t parallel_bond_loop(const DiscArrays& d, const PairArrays& p, const PairLaw& law,
                          const PairEnergy& en, size_t begin, size_t end) {
  const uint32_t* __restrict I = p.i;
  const uint32_t* __restrict J = p.j;
  double* __restrict FN = p.fn;
  double* __restrict FS = p.fs;
  double* __restrict PN = p.pb_fn;
  double* __restrict PS = p.pb_fs;
  double* __restrict PM = p.pb_m;
  double* __restrict FX = p.fx;
  double* __restrict FY = p.fy;
  double* __restrict TI = p.ti;
  double* __restrict TJ = p.tj;
  uint8_t* __restrict ST = p.state;
  uint8_t* __restrict BR = p.broke;
  const double* __restrict W = d.w;
  double* __restrict EF = en.friction;
  double* __restrict EV = en.viscous;
  const double dt = law.dt;
  size_t broken = 0;
#pragma omp simd reduction(+ : broken)
  for (size_t k = begin; k < end; ++k) {
    const uint32_t i = I[k], j = J[k];
    const PairGeom g = geom(d, i, j);
    const double kn = kOneMat ? law.kn : law.kn_k[k];
    const double ks = kOneMat ? law.ks : law.ks_k[k];
    const double mu = kOneMat ? law.mu : law.mu_k[k];
    const bool touch = g.overlap > 0.0;
    const double fs_old = FS[k];
    double fn = 0.0, fs = fs_old;
    kernels::linear_contact(kn, ks, mu, g.overlap, g.vs * dt, fn, fs);
    fn = touch ? fn : 0.0;
    fs = touch ? fs : 0.0;
    const kernels::ParallelBondConsts c{law.rbar[k],    law.area[k],    law.inertia[k],
                                        law.kn_area[k], law.ks_area[k], law.kn_inertia[k]};
    double fbn = PN[k], fbs = PS[k], mb = PM[k];
    const double vn = g.dvx * g.nx + g.dvy * g.ny;
    const int kind = kernels::parallel_bond(c, law.tn[k], law.ts[k], -vn * dt, g.vs * dt,
                                            (W[j] - W[i]) * dt, fbn, fbs, mb);
    const bool held = kind == kIntact;
    PN[k] = fbn;
    PS[k] = fbs;
    PM[k] = mb;
    const double bn = held ? fbn : 0.0, bs = held ? fbs : 0.0, bm = held ? mb : 0.0;
    FN[k] = fn;
    FS[k] = fs;
    double ftn = fn + bn, fts = fs + bs;
    if (kViscous) {
      ftn -= law.cn[k] * vn;
      fts -= law.cs[k] * g.vs;
    }
    FX[k] = ftn * g.nx + fts * -g.ny;
    FY[k] = ftn * g.ny + fts * g.nx;
    TI[k] = -g.ai * fts - bm;
    TJ[k] = -g.aj * fts + bm;
    ST[k] = uint8_t((touch ? kPairTouching : kPairIdle) | kPairBondStiff);
    BR[k] = uint8_t(kind);
    broken += held ? 0 : 1;
    if (kEnergy) {
      EF[k] = friction_work(fs_old, fs, ks, mu * fn, g.vs * dt, touch);
      if (kViscous) EV[k] = (law.cn[k] * vn * vn + law.cs[k] * g.vs * g.vs) * dt;
    }
  }
  return broken;
}

// Sum of the forces on discs [begin, end): gravity, walls, then the pairs in ascending
// partner id (the order of 12f891a's CSR, whatever the disc order). Scalar: the rows
// are short and of unequal length. (MEM: 1 index + 3 gathered doubles per contact)
template <bool kWalls, bool kGravity>
void gather_loop(const DiscUpdate& u, size_t begin, size_t end) {
  const uint32_t* __restrict start = u.start;
  const uint32_t* __restrict mid = u.mid;
  const uint32_t* __restrict adj = u.adj;
  const double* __restrict cfx = u.cfx;
  const double* __restrict cfy = u.cfy;
  const double* __restrict cti = u.cti;
  const double* __restrict ctj = u.ctj;
  double* __restrict wfx = u.wfx;
  double* __restrict wfy = u.wfy;
  double* __restrict wt = u.wt;
  double* __restrict pfx = u.fx;
  double* __restrict pfy = u.fy;
  double* __restrict pt = u.t;
  const double* __restrict mass = u.m;
  for (size_t q = begin; q < end; ++q) {
    double fx = 0.0, fy = 0.0, t = 0.0;
    if (kGravity) fx = mass[q] * u.gx, fy = mass[q] * u.gy;
    if (kWalls) {
      fx += wfx[q];
      fy += wfy[q];
      t += wt[q];
      wfx[q] = wfy[q] = wt[q] = 0.0;
    }
    for (uint32_t a = start[q]; a < mid[q]; ++a) {
      const uint32_t k = adj[a];
      fx += cfx[k];
      fy += cfy[k];
      t += ctj[k];
    }
    for (uint32_t a = mid[q]; a < start[q + 1]; ++a) {
      const uint32_t k = adj[a];
      fx -= cfx[k];
      fy -= cfy[k];
      t += cti[k];
    }
    pfx[q] = fx;
    pfy[q] = fy;
    pt[q] = t;
  }
}

// Local damping and the centred-difference update of discs [begin, end); returns the
// largest squared displacement since the last rebuild. (MEM: ~17 doubles a disc)
template <bool kDamp, bool kGravity, bool kEnergy>
double integrate_loop(const DiscUpdate& u, size_t begin, size_t end) {
  double* __restrict x = u.x;
  double* __restrict y = u.y;
  double* __restrict th = u.theta;
  double* __restrict vx = u.vx;
  double* __restrict vy = u.vy;
  double* __restrict w = u.w;
  const double* __restrict pfx = u.fx;
  const double* __restrict pfy = u.fy;
  const double* __restrict pt = u.t;
  const double* __restrict mass = u.m;
  const double* __restrict inv_m = u.inv_m;
  const double* __restrict inv_i = u.inv_i;
  const uint8_t* __restrict fixity = u.fix;
  const double* __restrict xr = u.x_ref;
  const double* __restrict yr = u.y_ref;
  double* __restrict dw = u.damping_work;
  double* __restrict bw = u.body_work;
  const double dt = u.dt, alpha = u.alpha;
  double maxd2 = 0.0;
#pragma omp simd reduction(max : maxd2)
  for (size_t q = begin; q < end; ++q) {
    const double f0x = pfx[q], f0y = pfy[q], t0 = pt[q];
    const double ux0 = vx[q], uy0 = vy[q], uw0 = w[q];
    double fx = f0x, fy = f0y, t = t0;
    if (kDamp) {
      fx = kernels::local_damping(fx, ux0, alpha);
      fy = kernels::local_damping(fy, uy0, alpha);
      t = kernels::local_damping(t, uw0, alpha);
    }
    const uint8_t fix = fixity[q];
    const bool free_x = !(fix & kFixX), free_y = !(fix & kFixY), free_r = !(fix & kFixRot);
    const double ux = free_x ? kernels::advance_velocity(ux0, fx, inv_m[q], dt) : ux0;
    const double uy = free_y ? kernels::advance_velocity(uy0, fy, inv_m[q], dt) : uy0;
    const double uw = free_r ? kernels::advance_velocity(uw0, t, inv_i[q], dt) : uw0;
    vx[q] = ux;
    vy[q] = uy;
    w[q] = uw;
    const double nx = x[q] + ux * dt, ny = y[q] + uy * dt;
    x[q] = nx;
    y[q] = ny;
    th[q] += uw * dt;
    const double ddx = nx - xr[q], ddy = ny - yr[q];
    const double d2 = ddx * ddx + ddy * ddy;
    maxd2 = d2 > maxd2 ? d2 : maxd2;
    if (kEnergy) {
      // Work of the damping force and of gravity at the step's mean velocity.
      const double mx = 0.5 * (ux0 + ux), my = 0.5 * (uy0 + uy), mw = 0.5 * (uw0 + uw);
      const double ex = free_x ? (f0x - fx) * mx : 0.0, ey = free_y ? (f0y - fy) * my : 0.0;
      const double er = free_r ? (t0 - t) * mw : 0.0;
      dw[q] = (ex + ey + er) * dt;
      if (kGravity)
        bw[q] = ((free_x ? mass[q] * u.gx * mx : 0.0) + (free_y ? mass[q] * u.gy * my : 0.0)) * dt;
    }
  }
  return maxd2;
}

// Run-time choice of the template variants.
size_t contacts(const DiscArrays& d, const PairArrays& p, const PairLaw& l, const PairEnergy& e,
                size_t b, size_t n, PairVariant v) {
#define ROCKCUT_PAIR(loop)                                               \
  if (v.energy) {                                                        \
    if (v.viscous)                                                       \
      return v.one_material ? loop<true, true, true>(d, p, l, e, b, n)   \
                            : loop<false, true, true>(d, p, l, e, b, n); \
    return v.one_material ? loop<true, false, true>(d, p, l, e, b, n)    \
                          : loop<false, false, true>(d, p, l, e, b, n);  \
  }                                                                      \
  if (v.viscous)                                                         \
    return v.one_material ? loop<true, true, false>(d, p, l, e, b, n)    \
                          : loop<false, true, false>(d, p, l, e, b, n);  \
  return v.one_material ? loop<true, false, false>(d, p, l, e, b, n)     \
                        : loop<false, false, false>(d, p, l, e, b, n);
  ROCKCUT_PAIR(contact_loop)
}
size_t contact_bonds(const DiscArrays& d, const PairArrays& p, const PairLaw& l,
                     const PairEnergy& e, size_t b, size_t n,
                     PairVariant v){ROCKCUT_PAIR(contact_bond_loop)} size_t
    parallel_bonds(const DiscArrays& d, const PairArrays& p, const PairLaw& l, const PairEnergy& e,
                   size_t b, size_t n, PairVariant v) {
  ROCKCUT_PAIR(parallel_bond_loop)
#undef ROCKCUT_PAIR
}

void gather(const DiscUpdate& u, size_t b, size_t n, DiscVariant v) {
  if (v.walls)
    v.gravity ? gather_loop<true, true>(u, b, n) : gather_loop<true, false>(u, b, n);
  else
    v.gravity ? gather_loop<false, true>(u, b, n) : gather_loop<false, false>(u, b, n);
}

double integrate(const DiscUpdate& u, size_t b, size_t n, DiscVariant v) {
  if (v.energy) {
    if (v.damping)
      return v.gravity ? integrate_loop<true, true, true>(u, b, n)
                       : integrate_loop<true, false, true>(u, b, n);
    return v.gravity ? integrate_loop<false, true, true>(u, b, n)
                     : integrate_loop<false, false, true>(u, b, n);
  }
  if (v.damping)
    return v.gravity ? integrate_loop<true, true, false>(u, b, n)
                     : integrate_loop<true, false, false>(u, b, n);
  return v.gravity ? integrate_loop<false, true, false>(u, b, n)
                   : integrate_loop<false, false, false>(u, b, n);
}

}  // namespace

#define ROCKCUT_STR2(x) #x
#define ROCKCUT_STR(x) ROCKCUT_STR2(x)
extern const KernelSet kSet = {
    ROCKCUT_STR(ROCKCUT_SIMD_NS), contacts, contact_bonds, parallel_bonds, gather, integrate};

}  // namespace rockcut::simd::ROCKCUT_SIMD_NS
