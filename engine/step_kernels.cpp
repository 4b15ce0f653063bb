// rockcut: the hot loops of a step (see step_kernels.hpp). This file is compiled once per
// instruction set into namespace rockcut::simd::ROCKCUT_SIMD_NS.
//
// The pair kernels run four pairs at a time in kernels::Vec4 lanes (GCC vector
// extensions: AVX2 registers where the target has them, two SSE2 registers where not),
// and the last few pairs one at a time, through one template body: T = Vec4 or double.
// The two discs of each lane come from the packed DiscHot records (one 64-byte line a
// disc) with two loads a disc and a transpose, where per-array gathers were slower (GCC
// emulates them with scalar loads on this target, and the loop spilled). The laws are
// kernels/contact_laws.hpp's, operand for operand, so every lane width, every ISA and
// the scalar reference give the same bits.
#include "engine/step_kernels.hpp"

#include <cmath>
#include <cstdint>
#include <cstring>

#include "engine/contacts.hpp"
#include "engine/state.hpp"
#include "kernels/contact_laws.hpp"
#include "kernels/lanes.hpp"
#include "kernels/motion.hpp"

#ifndef ROCKCUT_SIMD_NS
#error "compile with -DROCKCUT_SIMD_NS=<isa>"
#endif

namespace rockcut::simd::ROCKCUT_SIMD_NS {
namespace {

// The lane helpers must melt into the loops: a call passes Vec4 through memory.
#define ROCKCUT_LANE inline __attribute__((always_inline))

using kernels::Mask;
using kernels::Mask4;
using kernels::select;
using kernels::Vec4;

// Lane access: one value (double) or four (Vec4). (MEM: contiguous)
template <class T>
ROCKCUT_LANE T load(const double* p);
template <>
ROCKCUT_LANE double load<double>(const double* p) {
  return *p;
}
template <>
ROCKCUT_LANE Vec4 load<Vec4>(const double* p) {
  Vec4 v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
ROCKCUT_LANE void store(double* p, double v) { *p = v; }
ROCKCUT_LANE void store(double* p, Vec4 v) { std::memcpy(p, &v, sizeof v); }
ROCKCUT_LANE void store_byte(uint8_t* p, bool m, uint8_t yes, uint8_t no) { *p = m ? yes : no; }
ROCKCUT_LANE int mask_bits(Mask4 m) {
#if defined(__AVX__)
  return __builtin_ia32_movmskpd256((Vec4)m);
#else
  return int(m[0] & 1) | int(m[1] & 2) | int(m[2] & 4) | int(m[3] & 8);
#endif
}
// Lane l's byte is yes where m is set, else no: four bytes from a 16-entry table.
ROCKCUT_LANE void store_byte(uint8_t* p, Mask4 m, uint8_t yes, uint8_t no) {
  const int bits = mask_bits(m);
  uint8_t b[4];
  for (int l = 0; l < 4; ++l) b[l] = (bits >> l) & 1 ? yes : no;
  std::memcpy(p, b, 4);
}
// The break kind of each lane (kernels::BreakKind; tensile and shear never both).
ROCKCUT_LANE void store_kind(uint8_t* p, bool tensile, bool shear) {
  *p = uint8_t(tensile ? kernels::kTensileBreak : (shear ? kernels::kShearBreak : 0));
}
ROCKCUT_LANE void store_kind(uint8_t* p, Mask4 tensile, Mask4 shear) {
  const int t = mask_bits(tensile), s = mask_bits(shear);
  for (int l = 0; l < 4; ++l)
    p[l] = uint8_t((t >> l) & 1 ? kernels::kTensileBreak : ((s >> l) & 1 ? kernels::kShearBreak : 0));
}
template <class T>
ROCKCUT_LANE void store_same(uint8_t* p, uint8_t v) {
  std::memset(p, v, sizeof(T) / sizeof(double));
}
ROCKCUT_LANE bool select_mask(bool m, bool a, bool b) { return m ? a : b; }
ROCKCUT_LANE Mask4 select_mask(Mask4 m, Mask4 a, Mask4 b) { return (m & a) | (~m & b); }
ROCKCUT_LANE int64_t count(bool m) { return m ? 1 : 0; }
ROCKCUT_LANE int64_t count(Mask4 m) { return __builtin_popcount(unsigned(mask_bits(m))); }

// The discs of the lanes, idx[0 .. width), from their packed records.
ROCKCUT_LANE void discs(const DiscHot* h, const uint32_t* idx, double& x, double& y, double& vx, double& vy,
           double& w, double& r) {
  const DiscHot& d = h[*idx];
  x = d.x, y = d.y, vx = d.vx, vy = d.vy, w = d.w, r = d.r;
}
ROCKCUT_LANE void discs(const DiscHot* h, const uint32_t* idx, Vec4& x, Vec4& y, Vec4& vx,
                        Vec4& vy, Vec4& w, Vec4& r) {
  // Two aligned loads a disc (the records are 64-byte aligned): (x, y, vx, vy), (w, r, -, -).
  const Vec4* a0 = reinterpret_cast<const Vec4*>(&h[idx[0]]);
  const Vec4* a1 = reinterpret_cast<const Vec4*>(&h[idx[1]]);
  const Vec4* a2 = reinterpret_cast<const Vec4*>(&h[idx[2]]);
  const Vec4* a3 = reinterpret_cast<const Vec4*>(&h[idx[3]]);
  // 4 x 4 transpose of the first halves.
  const Vec4 t0 = __builtin_shuffle(a0[0], a1[0], Mask4{0, 4, 2, 6});  // x0 x1 vx0 vx1
  const Vec4 t1 = __builtin_shuffle(a0[0], a1[0], Mask4{1, 5, 3, 7});  // y0 y1 vy0 vy1
  const Vec4 t2 = __builtin_shuffle(a2[0], a3[0], Mask4{0, 4, 2, 6});
  const Vec4 t3 = __builtin_shuffle(a2[0], a3[0], Mask4{1, 5, 3, 7});
  x = __builtin_shuffle(t0, t2, Mask4{0, 1, 4, 5});
  vx = __builtin_shuffle(t0, t2, Mask4{2, 3, 6, 7});
  y = __builtin_shuffle(t1, t3, Mask4{0, 1, 4, 5});
  vy = __builtin_shuffle(t1, t3, Mask4{2, 3, 6, 7});
  // w and r from the second halves.
  const Vec4 u0 = __builtin_shuffle(a0[1], a1[1], Mask4{0, 4, 2, 6});  // w0 w1 - -
  const Vec4 u1 = __builtin_shuffle(a0[1], a1[1], Mask4{1, 5, 3, 7});  // r0 r1 - -
  const Vec4 u2 = __builtin_shuffle(a2[1], a3[1], Mask4{0, 4, 2, 6});
  const Vec4 u3 = __builtin_shuffle(a2[1], a3[1], Mask4{1, 5, 3, 7});
  w = __builtin_shuffle(u0, u2, Mask4{0, 1, 4, 5});
  r = __builtin_shuffle(u1, u3, Mask4{0, 1, 4, 5});
}

// The geometry of the lanes' pairs shared by every law: normal, overlap, contact arms,
// relative velocity along t = (-ny, nx) at the contact point. (FLOPS: ~25)
template <class T>
struct Geom {
  T nx, ny, overlap, ai, aj, dvx, dvy, vs, d2, rsum, wi, wj;
};

template <class T>
ROCKCUT_LANE Geom<T> geom(const DiscHot* h, const uint32_t* i, const uint32_t* j) {
  T xi, yi, vxi, vyi, wi, ri, xj, yj, vxj, vyj, wj, rj;
  discs(h, i, xi, yi, vxi, vyi, wi, ri);
  discs(h, j, xj, yj, vxj, vyj, wj, rj);
  Geom<T> g;
  const T dx = xj - xi, dy = yj - yi;
  g.d2 = dx * dx + dy * dy;
  g.rsum = ri + rj;
  const T dd = kernels::sqrt_of(g.d2), inv_d = 1.0 / dd;
  g.nx = dx * inv_d;
  g.ny = dy * inv_d;
  g.overlap = g.rsum - dd;
  g.ai = ri - 0.5 * g.overlap;
  g.aj = rj - 0.5 * g.overlap;
  g.dvx = vxj - vxi;
  g.dvy = vyj - vyi;
  g.vs = g.dvx * -g.ny + g.dvy * g.nx - g.aj * wj - g.ai * wi;
  g.wi = wi;
  g.wj = wj;
  return g;
}

// Energy a linear contact's shear spring loses this step [J]: where the trial force
// fs_old - ks dus passed the Coulomb limit, the slip (the displacement the spring did not
// take) at the mean force; where the pair stopped touching, the spring's energy.
template <class T>
ROCKCUT_LANE T friction_work(T fs_old, T fs, T ks, T lim, T dus, Mask<T> touch) {
  const T trial = fs_old - ks * dus;
  const Mask<T> slipped = kernels::either(trial > lim, trial < -lim);
  const T slip = dus - (fs_old - fs) / ks;
  const T slid = -0.5 * (fs_old + fs) * slip, let_go = 0.5 * fs_old * fs_old / ks;
  return select(touch, select(slipped, slid, T{}), let_go);
}

// The per-pair constants of the lanes: the one material's, or the pairs' own.
template <class T, bool kOneMat>
ROCKCUT_LANE void law_of(const PairLaw& law, size_t k, T& kn, T& ks, T& mu) {
  if (kOneMat) {
    kn = T{} + law.kn;  // hoisted out of the loop by the compiler: law is a local copy
    ks = T{} + law.ks;
    mu = T{} + law.mu;
  } else {
    kn = load<T>(law.kn_k + k);
    ks = load<T>(law.ks_k + k);
    mu = load<T>(law.mu_k + k);
  }
}

// Runs body<Vec4>(k) over blocks of four pairs, then body<double>(k) over the rest.
template <class Body>
ROCKCUT_LANE void over_lanes(size_t begin, size_t end, Body&& body) {
  size_t k = begin;
  for (; k + 4 <= end; k += 4) body(Vec4{}, k);
  for (; k < end; ++k) body(0.0, k);
}

// What an unbonded pair's law gives for the lanes: linear contact with Coulomb slip
// where they overlap, nothing where they are not near (the contact kernel's, and the
// bond kernels' for a bond broken since the last rebuild).
template <class T>
struct Unbonded {
  T fn, fs, fx, fy, ti, tj, friction, viscous;
  Mask<T> near, touch;
};

template <class T, bool kViscous, bool kEnergy>
ROCKCUT_LANE Unbonded<T> unbonded(const Geom<T>& g, T kn, T ks, T mu, T fs_old, T cn, T cs,
                                  double dt) {
  Unbonded<T> u;
  u.near = g.d2 < g.rsum * g.rsum;
  u.touch = kernels::both(u.near, g.overlap > T{});
  const T dus = g.vs * dt;
  T fn{}, fs = fs_old;
  kernels::linear_contact(kn, ks, mu, g.overlap, dus, fn, fs);
  fn = select(u.touch, fn, T{});
  fs = select(u.touch, fs, T{});
  T ftn = fn + 0.0, fts = fs + 0.0;
  const T vn = g.dvx * g.nx + g.dvy * g.ny;
  if (kViscous) {
    ftn -= cn * vn;
    fts -= cs * g.vs;
  }
  u.fn = select(u.near, fn, T{});
  u.fs = select(u.near, fs, T{});
  u.fx = select(u.near, ftn * g.nx + fts * -g.ny, T{});
  u.fy = select(u.near, ftn * g.ny + fts * g.nx, T{});
  u.ti = select(u.near, -g.ai * fts, T{});
  u.tj = select(u.near, -g.aj * fts + 0.0, T{});
  if (kEnergy) {
    u.friction = friction_work(fs_old, fs, ks, mu * fn, dus, u.touch);
    u.viscous = kViscous ? select(u.near, (cn * vn * vn + cs * g.vs * g.vs) * dt, T{}) : T{};
  }
  return u;
}

template <class T, bool kViscous>
ROCKCUT_LANE void dashpots(const PairLaw& law, size_t k, T& cn, T& cs) {
  cn = kViscous ? load<T>(law.cn + k) : T{};
  cs = kViscous ? load<T>(law.cs + k) : T{};
}

// Unbonded pairs. (MEM: 2 indices, 2 disc lines a side, 2 loads, 7 stores; FLOPS: ~40)
template <bool kOneMat, bool kViscous, bool kEnergy>
size_t contact_loop(const DiscArrays& d_in, const PairArrays& p_in, const PairLaw& law_in,
                    const PairEnergy& en_in, size_t begin, size_t end) {
  // Local copies: their pointers then stay in registers (a store through a double* could
  // otherwise have changed the caller's structs, and they would be reloaded every block).
  const DiscArrays d = d_in;
  const PairArrays p = p_in;
  const PairLaw law = law_in;
  const PairEnergy en = en_in;
  over_lanes(begin, end, [&](auto lanes, size_t k) {
    using T = decltype(lanes);
    const Geom<T> g = geom<T>(d.hot, p.i + k, p.j + k);
    T kn, ks, mu, cn, cs;
    law_of<T, kOneMat>(law, k, kn, ks, mu);
    dashpots<T, kViscous>(law, k, cn, cs);
    const Unbonded<T> u =
        unbonded<T, kViscous, kEnergy>(g, kn, ks, mu, load<T>(p.fs + k), cn, cs, law.dt);
    store(p.fn + k, u.fn);
    store(p.fs + k, u.fs);
    store(p.fx + k, u.fx);
    store(p.fy + k, u.fy);
    store(p.ti + k, u.ti);
    store(p.tj + k, u.tj);
    store_byte(p.state + k, u.touch, kPairTouching, kPairIdle);
    if (kEnergy) {
      store(en.friction + k, u.friction);
      if (kViscous) store(en.viscous + k, u.viscous);
    }
  });
  return 0;
}

// Contact bonds: tension carried, no slip; breaks flagged. A broken lane keeps its
// forces at the break in fn, fs (for the released energy); the serial pass after the
// loop (engine/forces.cpp) then stores the forces after the break, and marks the bond
// dead (NaN strengths): until the next rebuild moves it to the unbonded list, its lane
// runs the unbonded law. (FLOPS: ~30, and ~40 for the unbonded law of dead lanes)
template <bool kOneMat, bool kViscous, bool kEnergy>
size_t contact_bond_loop(const DiscArrays& d_in, const PairArrays& p_in, const PairLaw& law_in,
                         const PairEnergy& en_in, size_t begin, size_t end) {
  const DiscArrays d = d_in;
  const PairArrays p = p_in;
  const PairLaw law = law_in;
  const PairEnergy en = en_in;
  const double dt = law.dt;
  int64_t broken = 0;
  over_lanes(begin, end, [&](auto lanes, size_t k) {
    using T = decltype(lanes);
    const Geom<T> g = geom<T>(d.hot, p.i + k, p.j + k);
    T kn, ks, mu, cn, cs;
    law_of<T, kOneMat>(law, k, kn, ks, mu);
    dashpots<T, kViscous>(law, k, cn, cs);
    const T tn = load<T>(law.tn + k), fs_old = load<T>(p.fs + k);
    const Mask<T> dead = tn != tn;
    T fn = load<T>(p.fn + k), fs = fs_old, fnb, fsb;
    Mask<T> tensile, shear;
    kernels::contact_bond(kn, ks, mu, tn, load<T>(law.ts + k), g.overlap, g.vs * dt, fn, fs, fnb,
                          fsb, tensile, shear);
    T ftn = fn + 0.0, fts = fs + 0.0;
    const T vn = g.dvx * g.nx + g.dvy * g.ny;
    if (kViscous) {
      ftn -= cn * vn;
      fts -= cs * g.vs;
    }
    const Unbonded<T> u = unbonded<T, kViscous, kEnergy>(g, kn, ks, mu, fs_old, cn, cs, dt);
    const Mask<T> broke = kernels::either(tensile, shear);
    store(p.fn + k, select(dead, u.fn, select(broke, fnb, fn)));
    store(p.fs + k, select(dead, u.fs, select(broke, fsb, fs)));
    store(p.fx + k, select(dead, u.fx, ftn * g.nx + fts * -g.ny));
    store(p.fy + k, select(dead, u.fy, ftn * g.ny + fts * g.nx));
    store(p.ti + k, select(dead, u.ti, -g.ai * fts));
    store(p.tj + k, select(dead, u.tj, -g.aj * fts + 0.0));
    store_byte(p.state + k, kernels::either(u.touch, kernels::negate(dead)), kPairTouching,
               kPairIdle);
    // Rare: the kinds are written only where a lane broke (record_breaks clears them).
    if (const int64_t n = count(broke)) {
      store_kind(p.broke + k, tensile, shear);
      broken += n;
    }
    if (kEnergy) {
      store(en.friction + k, select(dead, u.friction, T{}));
      if (kViscous) store(en.viscous + k, select(dead, u.viscous, (cn * vn * vn + cs * g.vs * g.vs) * dt));
    }
  });
  return size_t(broken);
}

// Parallel bonds: the linear contact (with slip) where the discs overlap, plus the
// cement's force and moment. A broken lane keeps the cement's forces at the break; a
// dead one (see contact_bond_loop) runs the unbonded law with no cement.
template <bool kOneMat, bool kViscous, bool kEnergy>
size_t parallel_bond_loop(const DiscArrays& d_in, const PairArrays& p_in, const PairLaw& law_in,
                          const PairEnergy& en_in, size_t begin, size_t end) {
  const DiscArrays d = d_in;
  const PairArrays p = p_in;
  const PairLaw law = law_in;
  const PairEnergy en = en_in;
  const double dt = law.dt;
  int64_t broken = 0;
  over_lanes(begin, end, [&](auto lanes, size_t k) {
    using T = decltype(lanes);
    const Geom<T> g = geom<T>(d.hot, p.i + k, p.j + k);
    T kn, ks, mu, cn, cs;
    law_of<T, kOneMat>(law, k, kn, ks, mu);
    dashpots<T, kViscous>(law, k, cn, cs);
    const T tn = load<T>(law.tn + k);
    const Mask<T> dead = tn != tn;
    const Mask<T> touch = g.overlap > T{};
    const T fs_old = load<T>(p.fs + k), dus = g.vs * dt;
    T fn{}, fs = fs_old;
    kernels::linear_contact(kn, ks, mu, g.overlap, dus, fn, fs);
    fn = select(touch, fn, T{});
    fs = select(touch, fs, T{});
    const kernels::ParallelBondConstsOf<T> c{
        load<T>(law.rbar + k),    load<T>(law.area + k),    load<T>(law.inertia + k),
        load<T>(law.kn_area + k), load<T>(law.ks_area + k), load<T>(law.kn_inertia + k)};
    T fbn = load<T>(p.pb_fn + k), fbs = load<T>(p.pb_fs + k), mb = load<T>(p.pb_m + k);
    const T vn = g.dvx * g.nx + g.dvy * g.ny;
    Mask<T> tensile, shear;
    kernels::parallel_bond(c, tn, load<T>(law.ts + k), -vn * dt, dus, (g.wj - g.wi) * dt, fbn,
                           fbs, mb, tensile, shear);
    const Mask<T> broke = kernels::either(tensile, shear);
    store(p.pb_fn + k, select(dead, T{}, fbn));
    store(p.pb_fs + k, select(dead, T{}, fbs));
    store(p.pb_m + k, select(dead, T{}, mb));
    const T bn = select(broke, T{}, fbn), bs = select(broke, T{}, fbs);
    const T bm = select(broke, T{}, mb);
    T ftn = fn + bn, fts = fs + bs;
    if (kViscous) {
      ftn -= cn * vn;
      fts -= cs * g.vs;
    }
    const Unbonded<T> u = unbonded<T, kViscous, kEnergy>(g, kn, ks, mu, fs_old, cn, cs, dt);
    store(p.fn + k, select(dead, u.fn, fn));
    store(p.fs + k, select(dead, u.fs, fs));
    store(p.fx + k, select(dead, u.fx, ftn * g.nx + fts * -g.ny));
    store(p.fy + k, select(dead, u.fy, ftn * g.ny + fts * g.nx));
    store(p.ti + k, select(dead, u.ti, -g.ai * fts - bm));
    store(p.tj + k, select(dead, u.tj, -g.aj * fts + bm));
    const Mask<T> touching = select_mask(dead, u.touch, touch);
    uint8_t st[4];
    store_byte(st, touching, kPairTouching, kPairIdle);
    store_byte(p.state + k, dead, 0, kPairBondStiff);
    for (size_t l = 0; l < sizeof(T) / sizeof(double); ++l) p.state[k + l] |= st[l];
    if (const int64_t n = count(broke)) {
      store_kind(p.broke + k, tensile, shear);
      broken += n;
    }
    if (kEnergy) {
      store(en.friction + k, select(dead, u.friction, friction_work(fs_old, fs, ks, mu * fn, dus, touch)));
      if (kViscous) store(en.viscous + k, select(dead, u.viscous, (cn * vn * vn + cs * g.vs * g.vs) * dt));
    }
  });
  return size_t(broken);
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

// The pair kernels' view of the discs. (MEM: 6 loads, 1 line stored a disc)
void pack(const DiscSource& s, DiscHot* out, size_t begin, size_t end) {
  const double* __restrict x = s.x;
  const double* __restrict y = s.y;
  const double* __restrict vx = s.vx;
  const double* __restrict vy = s.vy;
  const double* __restrict w = s.w;
  const double* __restrict r = s.r;
  DiscHot* __restrict h = out;
  for (size_t q = begin; q < end; ++q) h[q] = DiscHot{x[q], y[q], vx[q], vy[q], w[q], r[q], 0.0, 0.0};
}

}  // namespace

#define ROCKCUT_STR2(x) #x
#define ROCKCUT_STR(x) ROCKCUT_STR2(x)
extern const KernelSet kSet = {
    ROCKCUT_STR(ROCKCUT_SIMD_NS), pack, contacts, contact_bonds, parallel_bonds, gather, integrate};

}  // namespace rockcut::simd::ROCKCUT_SIMD_NS
