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

#include <array>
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
ROCKCUT_LANE int mask_bits(Mask4 m) {
#if defined(__AVX__)
  return __builtin_ia32_movmskpd256((Vec4)m);
#else
  return int(m[0] & 1) | int(m[1] & 2) | int(m[2] & 4) | int(m[3] & 8);
#endif
}
// A byte a lane: Yes where m is set, else No. Four lanes are four bytes (lane l is byte l)
// looked up by the mask's bits, so a block's bytes cost one load and one store, not a
// bit test and a byte store a lane.
static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "lane l is byte l of the word");
constexpr std::array<uint32_t, 16> byte_table(uint8_t yes, uint8_t no) {
  std::array<uint32_t, 16> t{};
  for (int bits = 0; bits < 16; ++bits)
    for (int l = 0; l < 4; ++l) t[bits] |= uint32_t((bits >> l) & 1 ? yes : no) << (8 * l);
  return t;
}
template <uint8_t Yes, uint8_t No>
ROCKCUT_LANE uint8_t lane_bytes(bool m) {
  return m ? Yes : No;
}
template <uint8_t Yes, uint8_t No>
ROCKCUT_LANE uint32_t lane_bytes(Mask4 m) {
  static constexpr std::array<uint32_t, 16> kTable = byte_table(Yes, No);
  return kTable[mask_bits(m)];
}
ROCKCUT_LANE void store_bytes(uint8_t* p, uint8_t b) { *p = b; }
ROCKCUT_LANE void store_bytes(uint8_t* p, uint32_t b) { std::memcpy(p, &b, sizeof b); }

// A pair's outputs: the force on j (ContactList::fx, fy) and both ends' records for the
// gather: {-f, ti} on i, {+f, tj} on j (adding -f is subtracting f, bit for bit).
ROCKCUT_LANE void store_ends(const PairArrays& p, size_t k, double fx, double fy, double ti,
                             double tj) {
  p.fx[k] = fx;
  p.fy[k] = fy;
  p.ends[2 * k] = EndForce{-fx, -fy, ti, 0.0};
  p.ends[2 * k + 1] = EndForce{fx, fy, tj, 0.0};
}
ROCKCUT_LANE void store_ends(const PairArrays& p, size_t k, Vec4 fx, Vec4 fy, Vec4 ti, Vec4 tj) {
  store(p.fx + k, fx);
  store(p.fy + k, fy);
  // Two 4 x 4 transposes: lanes (fx, fy, t, 0) become one record a pair end.
  const Vec4 z{}, nx = -fx, ny = -fy;
  Vec4* e = reinterpret_cast<Vec4*>(p.ends + 2 * k);
  const Vec4 a0 = __builtin_shufflevector(nx, ny, 0, 4, 2, 6);  // -fx0 -fy0 -fx2 -fy2
  const Vec4 a1 = __builtin_shufflevector(nx, ny, 1, 5, 3, 7);
  const Vec4 a2 = __builtin_shufflevector(ti, z, 0, 4, 2, 6);  // ti0 0 ti2 0
  const Vec4 a3 = __builtin_shufflevector(ti, z, 1, 5, 3, 7);
  const Vec4 b0 = __builtin_shufflevector(fx, fy, 0, 4, 2, 6);
  const Vec4 b1 = __builtin_shufflevector(fx, fy, 1, 5, 3, 7);
  const Vec4 b2 = __builtin_shufflevector(tj, z, 0, 4, 2, 6);
  const Vec4 b3 = __builtin_shufflevector(tj, z, 1, 5, 3, 7);
  e[0] = __builtin_shufflevector(a0, a2, 0, 1, 4, 5);
  e[1] = __builtin_shufflevector(b0, b2, 0, 1, 4, 5);
  e[2] = __builtin_shufflevector(a1, a3, 0, 1, 4, 5);
  e[3] = __builtin_shufflevector(b1, b3, 0, 1, 4, 5);
  e[4] = __builtin_shufflevector(a0, a2, 2, 3, 6, 7);
  e[5] = __builtin_shufflevector(b0, b2, 2, 3, 6, 7);
  e[6] = __builtin_shufflevector(a1, a3, 2, 3, 6, 7);
  e[7] = __builtin_shufflevector(b1, b3, 2, 3, 6, 7);
}

// The break kind of each lane (kernels::BreakKind; tensile and shear never both).
ROCKCUT_LANE void store_kind(uint8_t* p, bool tensile, bool shear) {
  *p = uint8_t(tensile ? kernels::kTensileBreak : (shear ? kernels::kShearBreak : 0));
}
ROCKCUT_LANE void store_kind(uint8_t* p, Mask4 tensile, Mask4 shear) {
  const int t = mask_bits(tensile), s = mask_bits(shear);
  for (int l = 0; l < 4; ++l)
    p[l] =
        uint8_t((t >> l) & 1 ? kernels::kTensileBreak : ((s >> l) & 1 ? kernels::kShearBreak : 0));
}
template <class T>
ROCKCUT_LANE void store_same(uint8_t* p, uint8_t v) {
  std::memset(p, v, sizeof(T) / sizeof(double));
}
ROCKCUT_LANE bool select_mask(bool m, bool a, bool b) { return m ? a : b; }
ROCKCUT_LANE Mask4 select_mask(Mask4 m, Mask4 a, Mask4 b) { return (m & a) | (~m & b); }
ROCKCUT_LANE int64_t count(bool m) { return m ? 1 : 0; }
ROCKCUT_LANE bool any(bool m) { return m; }
ROCKCUT_LANE int64_t count(Mask4 m) { return __builtin_popcount(unsigned(mask_bits(m))); }
ROCKCUT_LANE bool any(Mask4 m) { return mask_bits(m) != 0; }

// The discs of the lanes, idx[0 .. width), from their packed records.
ROCKCUT_LANE void discs(const DiscHot* h, const uint32_t* idx, double& x, double& y, double& vx,
                        double& vy, double& w, double& r) {
  const DiscHot& d = h[*idx];
  x = d.x, y = d.y, r = d.r, vx = d.vx, vy = d.vy, w = d.w;
}
ROCKCUT_LANE void discs(const DiscHot* h, const uint32_t* idx, Vec4& x, Vec4& y, Vec4& vx, Vec4& vy,
                        Vec4& w, Vec4& r) {
  // Two aligned loads a disc (the records are 64-byte aligned): (x, y, theta, r) and
  // (vx, vy, w, 0), then a transpose of each four.
  const Vec4* a0 = reinterpret_cast<const Vec4*>(&h[idx[0]]);
  const Vec4* a1 = reinterpret_cast<const Vec4*>(&h[idx[1]]);
  const Vec4* a2 = reinterpret_cast<const Vec4*>(&h[idx[2]]);
  const Vec4* a3 = reinterpret_cast<const Vec4*>(&h[idx[3]]);
  const Vec4 t0 = __builtin_shufflevector(a0[0], a1[0], 0, 4, 2, 6);  // x0 x1 th0 th1
  const Vec4 t1 = __builtin_shufflevector(a0[0], a1[0], 1, 5, 3, 7);  // y0 y1 r0 r1
  const Vec4 t2 = __builtin_shufflevector(a2[0], a3[0], 0, 4, 2, 6);
  const Vec4 t3 = __builtin_shufflevector(a2[0], a3[0], 1, 5, 3, 7);
  x = __builtin_shufflevector(t0, t2, 0, 1, 4, 5);
  y = __builtin_shufflevector(t1, t3, 0, 1, 4, 5);
  r = __builtin_shufflevector(t1, t3, 2, 3, 6, 7);
  const Vec4 u0 = __builtin_shufflevector(a0[1], a1[1], 0, 4, 2, 6);  // vx0 vx1 w0 w1
  const Vec4 u1 = __builtin_shufflevector(a0[1], a1[1], 1, 5, 3, 7);  // vy0 vy1 0 0
  const Vec4 u2 = __builtin_shufflevector(a2[1], a3[1], 0, 4, 2, 6);
  const Vec4 u3 = __builtin_shufflevector(a2[1], a3[1], 1, 5, 3, 7);
  vx = __builtin_shufflevector(u0, u2, 0, 1, 4, 5);
  w = __builtin_shufflevector(u0, u2, 2, 3, 6, 7);
  vy = __builtin_shufflevector(u1, u3, 0, 1, 4, 5);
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
    const T fs_old = load<T>(p.fs + k);
    // Most unbonded pairs of a bonded rock are skin neighbours, apart: a block with no near
    // lane stores what the law gives it (no force, idle; a shear spring let go releases its
    // energy) without evaluating it.
    if (!any(g.d2 < g.rsum * g.rsum)) {
      const T z{};
      store(p.fn + k, z);
      store(p.fs + k, z);
      store_ends(p, k, z, z, z, z);
      store_bytes(p.state + k, lane_bytes<kPairIdle, kPairIdle>(Mask<T>{}));
      if (kEnergy) {
        store(en.friction + k, 0.5 * fs_old * fs_old / ks);
        if (kViscous) store(en.viscous + k, z);
      }
      return;
    }
    dashpots<T, kViscous>(law, k, cn, cs);
    const Unbonded<T> u = unbonded<T, kViscous, kEnergy>(g, kn, ks, mu, fs_old, cn, cs, law.dt);
    store(p.fn + k, u.fn);
    store(p.fs + k, u.fs);
    store_ends(p, k, u.fx, u.fy, u.ti, u.tj);
    store_bytes(p.state + k, lane_bytes<kPairTouching, kPairIdle>(u.touch));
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
    // A bond broken since the last rebuild is rare: its law only where a lane has one.
    Unbonded<T> u{};
    if (any(dead)) u = unbonded<T, kViscous, kEnergy>(g, kn, ks, mu, fs_old, cn, cs, dt);
    const Mask<T> broke = kernels::either(tensile, shear);
    store(p.fn + k, select(dead, u.fn, select(broke, fnb, fn)));
    store(p.fs + k, select(dead, u.fs, select(broke, fsb, fs)));
    store_ends(p, k, select(dead, u.fx, ftn * g.nx + fts * -g.ny),
               select(dead, u.fy, ftn * g.ny + fts * g.nx), select(dead, u.ti, -g.ai * fts),
               select(dead, u.tj, -g.aj * fts + 0.0));
    store_bytes(p.state + k, lane_bytes<kPairTouching, kPairIdle>(
                                 kernels::either(u.touch, kernels::negate(dead))));
    // Rare: the kinds are written only where a lane broke (record_breaks clears them).
    if (const int64_t n = count(broke)) {
      store_kind(p.broke + k, tensile, shear);
      broken += n;
    }
    if (kEnergy) {
      store(en.friction + k, select(dead, u.friction, T{}));
      if (kViscous)
        store(en.viscous + k, select(dead, u.viscous, (cn * vn * vn + cs * g.vs * g.vs) * dt));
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
    const kernels::ParallelBondConstsOf<T> c{load<T>(law.rbar + k),    load<T>(law.area + k),
                                             load<T>(law.inertia + k), load<T>(law.kn_area + k),
                                             load<T>(law.ks_area + k), load<T>(law.kn_inertia + k)};
    T fbn = load<T>(p.pb_fn + k), fbs = load<T>(p.pb_fs + k), mb = load<T>(p.pb_m + k);
    const T vn = g.dvx * g.nx + g.dvy * g.ny;
    Mask<T> tensile, shear;
    kernels::parallel_bond(c, tn, load<T>(law.ts + k), -vn * dt, dus, (g.wj - g.wi) * dt, fbn, fbs,
                           mb, tensile, shear);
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
    Unbonded<T> u{};
    if (any(dead)) u = unbonded<T, kViscous, kEnergy>(g, kn, ks, mu, fs_old, cn, cs, dt);
    store(p.fn + k, select(dead, u.fn, fn));
    store(p.fs + k, select(dead, u.fs, fs));
    store_ends(p, k, select(dead, u.fx, ftn * g.nx + fts * -g.ny),
               select(dead, u.fy, ftn * g.ny + fts * g.nx), select(dead, u.ti, -g.ai * fts - bm),
               select(dead, u.tj, -g.aj * fts + bm));
    const Mask<T> touching = select_mask(dead, u.touch, touch);
    const auto st = lane_bytes<kPairTouching, kPairIdle>(touching);
    store_bytes(p.state + k, decltype(st)(st | lane_bytes<0, kPairBondStiff>(dead)));
    if (const int64_t n = count(broke)) {
      store_kind(p.broke + k, tensile, shear);
      broken += n;
    }
    if (kEnergy) {
      store(en.friction + k,
            select(dead, u.friction, friction_work(fs_old, fs, ks, mu * fn, dus, touch)));
      if (kViscous)
        store(en.viscous + k, select(dead, u.viscous, (cn * vn * vn + cs * g.vs * g.vs) * dt));
    }
  });
  return size_t(broken);
}

// A 4 x 4 transpose: rows of four discs (x, y, theta, r) become columns x, y, theta, r.
ROCKCUT_LANE void transpose(Vec4& r0, Vec4& r1, Vec4& r2, Vec4& r3) {
  const Vec4 t0 = __builtin_shufflevector(r0, r1, 0, 4, 2, 6);
  const Vec4 t1 = __builtin_shufflevector(r0, r1, 1, 5, 3, 7);
  const Vec4 t2 = __builtin_shufflevector(r2, r3, 0, 4, 2, 6);
  const Vec4 t3 = __builtin_shufflevector(r2, r3, 1, 5, 3, 7);
  r0 = __builtin_shufflevector(t0, t2, 0, 1, 4, 5);
  r1 = __builtin_shufflevector(t1, t3, 0, 1, 4, 5);
  r2 = __builtin_shufflevector(t0, t2, 2, 3, 6, 7);
  r3 = __builtin_shufflevector(t1, t3, 2, 3, 6, 7);
}

// The sum of disc q's pair ends, in ascending partner id (12f891a's order, whatever the
// disc order), onto f: its gravity and wall forces (fx, fy, t, 0).
ROCKCUT_LANE Vec4 add_ends(const DiscUpdate& u, size_t q, Vec4 f) {
  const Vec4* __restrict ends = reinterpret_cast<const Vec4*>(u.ends);
  for (uint32_t a = u.start[q]; a < u.start[q + 1]; ++a) f += ends[u.adj[a]];
  return f;
}

// Disc q's unbalanced force and torque (fx, fy, t, 0): gravity, walls, then its ends.
template <bool kWalls, bool kGravity>
ROCKCUT_LANE Vec4 disc_force(const DiscUpdate& u, size_t q) {
  Vec4 f{};
  if (kGravity) f = Vec4{u.m[q] * u.gx, u.m[q] * u.gy, 0.0, 0.0};
  if (kWalls) {
    f += Vec4{u.wfx[q], u.wfy[q], u.wt[q], 0.0};
    u.wfx[q] = u.wfy[q] = u.wt[q] = 0.0;
  }
  return add_ends(u, q, f);
}

// The same for four discs q .. q + 3, as columns fx, fy, t: gravity and walls added as
// columns (lane by lane the same sums as disc_force's), the ends row by row.
template <bool kWalls, bool kGravity>
ROCKCUT_LANE void block_force(const DiscUpdate& u, size_t q, Vec4& fx, Vec4& fy, Vec4& ft) {
  fx = fy = ft = Vec4{};
  if (kGravity) {
    const Vec4 m = load<Vec4>(u.m + q);
    fx = m * u.gx, fy = m * u.gy;
  }
  if (kWalls) {
    fx += load<Vec4>(u.wfx + q), fy += load<Vec4>(u.wfy + q), ft += load<Vec4>(u.wt + q);
    store(u.wfx + q, Vec4{}), store(u.wfy + q, Vec4{}), store(u.wt + q, Vec4{});
  }
  Vec4 f3{};
  transpose(fx, fy, ft, f3);
  fx = add_ends(u, q, fx), fy = add_ends(u, q + 1, fy);
  ft = add_ends(u, q + 2, ft), f3 = add_ends(u, q + 3, f3);
  transpose(fx, fy, ft, f3);
}

// One degree of freedom of T discs (or of one disc's lanes): local damping and the
// centred-difference update where it is free. Returns the new velocity; the work of the
// damping force at the step's mean velocity goes to e. Each lane computes the scalar
// expression of its degree of freedom, so rows and columns give the same bits.
template <bool kDamp, bool kEnergy, class T, class M>
ROCKCUT_LANE T advance(T f, T v0, T inv, M free, const DiscUpdate& u, T& e) {
  const T fd = kDamp ? kernels::local_damping(f, v0, u.alpha) : f;
  const T v1 = select(free, kernels::advance_velocity(v0, fd, inv, u.dt_kick), v0);
  if (kEnergy) e = select(free, (f - fd) * (0.5 * (v0 + v1)), T{});
  return v1;
}

// Lanes free to move of four discs: fixity flag bit b clear.
ROCKCUT_LANE Mask4 free_lanes(const uint8_t* fix, int b) {
  using Bytes4 = uint8_t __attribute__((vector_size(4)));
  Bytes4 f;
  std::memcpy(&f, fix, sizeof f);
  return (__builtin_convertvector(f, Mask4) & b) == 0;
}

// Four discs q .. q + 3 as columns (lanes = discs): their forces and records transposed,
// the update of each degree of freedom, and the records and arrays written back (the
// ParticleState arrays the rest of the program reads). Returns the lanes' largest squared
// displacement since the rebuild.
template <bool kWalls, bool kDamp, bool kGravity, bool kEnergy>
ROCKCUT_LANE Vec4 disc_block(const DiscUpdate& u, size_t q) {
  Vec4 fx, fy, ft;
  block_force<kWalls, kGravity>(u, q, fx, fy, ft);
  Vec4* hot = reinterpret_cast<Vec4*>(u.hot) + 2 * q;
  Vec4 x = hot[0], y = hot[2], th = hot[4], r = hot[6];
  Vec4 vx = hot[1], vy = hot[3], w = hot[5], z = hot[7];
  transpose(x, y, th, r);
  transpose(vx, vy, w, z);
  const uint8_t* fix = u.fix + q;
  const Vec4 inv_m = load<Vec4>(u.inv_m + q), vx0 = vx, vy0 = vy;
  const Mask4 free_x = free_lanes(fix, kFixX), free_y = free_lanes(fix, kFixY);
  Vec4 ex{}, ey{}, et{};
  vx = advance<kDamp, kEnergy>(fx, vx, inv_m, free_x, u, ex);
  vy = advance<kDamp, kEnergy>(fy, vy, inv_m, free_y, u, ey);
  w = advance<kDamp, kEnergy>(ft, w, load<Vec4>(u.inv_i + q), free_lanes(fix, kFixRot), u, et);
  x += vx * u.dt;
  y += vy * u.dt;
  th += w * u.dt;
  if (kEnergy) {
    store(u.damping_work + q, (ex + ey + et) * u.dt_kick);
    if (kGravity) {
      // The work of gravity at the step's mean velocity.
      const Vec4 m = load<Vec4>(u.m + q);
      const Vec4 gx = select(free_x, (m * u.gx) * (0.5 * (vx0 + vx)), Vec4{});
      const Vec4 gy = select(free_y, (m * u.gy) * (0.5 * (vy0 + vy)), Vec4{});
      store(u.body_work + q, (gx + gy) * u.dt_kick);
    }
  }
  const DiscSink& o = u.sink;
  store(o.x + q, x), store(o.y + q, y), store(o.theta + q, th);
  store(o.vx + q, vx), store(o.vy + q, vy), store(o.w + q, w);
  store(o.fx + q, fx), store(o.fy + q, fy), store(o.t + q, ft);
  const Vec4 dx = x - load<Vec4>(u.x_ref + q), dy = y - load<Vec4>(u.y_ref + q);
  transpose(x, y, th, r);
  transpose(vx, vy, w, z);
  hot[0] = x, hot[2] = y, hot[4] = th, hot[6] = r;
  hot[1] = vx, hot[3] = vy, hot[5] = w, hot[7] = z;
  return dx * dx + dy * dy;
}
// One disc as one row (lanes = degrees of freedom x, y, rotation): the tail of a block
// pass, the same expressions. Returns its squared displacement since the rebuild.
template <bool kWalls, bool kDamp, bool kGravity, bool kEnergy>
ROCKCUT_LANE double disc_row(const DiscUpdate& u, size_t q) {
  const Vec4 f = disc_force<kWalls, kGravity>(u, q);
  Vec4* hot = reinterpret_cast<Vec4*>(u.hot) + 2 * q;
  const Vec4 pos = hot[0], v0 = hot[1];  // (x, y, theta, r), (vx, vy, w, 0)
  const uint8_t fix = u.fix[q];
  const Mask4 free{fix & kFixX ? 0 : -1, fix & kFixY ? 0 : -1, fix & kFixRot ? 0 : -1, 0};
  const Vec4 inv{u.inv_m[q], u.inv_m[q], u.inv_i[q], 0.0};
  Vec4 e{};
  const Vec4 v1 = advance<kDamp, kEnergy>(f, v0, inv, free, u, e);
  const Vec4 p1 = pos + v1 * u.dt;  // r + 0 dt = r in the fourth lane
  hot[0] = p1;
  hot[1] = v1;
  if (kEnergy) {
    u.damping_work[q] = (e[0] + e[1] + e[2]) * u.dt_kick;
    if (kGravity) {
      const Vec4 mean = 0.5 * (v0 + v1);
      const Vec4 g = select(free, Vec4{u.m[q] * u.gx, u.m[q] * u.gy, 0.0, 0.0} * mean, Vec4{});
      u.body_work[q] = (g[0] + g[1]) * u.dt_kick;
    }
  }
  const DiscSink& o = u.sink;
  o.x[q] = p1[0], o.y[q] = p1[1], o.theta[q] = p1[2];
  o.vx[q] = v1[0], o.vy[q] = v1[1], o.w[q] = v1[2];
  o.fx[q] = f[0], o.fy[q] = f[1], o.t[q] = f[2];
  const double dx = p1[0] - u.x_ref[q], dy = p1[1] - u.y_ref[q];
  return dx * dx + dy * dy;
}

// The disc pass over discs [begin, end): each disc's force sum, local damping, the
// centred-difference update and the write-back of its arrays, four discs at a time
// (lanes = discs), the rest one at a time. Returns the largest squared displacement since
// the last rebuild (a max: the same whatever the grouping).
// (MEM: 1 index + 32 bytes a pair end; 64 bytes of record, ~12 doubles read and 9 written
// a disc)
template <bool kWalls, bool kDamp, bool kGravity, bool kEnergy>
double disc_loop(const DiscUpdate& u_in, size_t begin, size_t end) {
  const DiscUpdate u = u_in;
  Vec4 big{};
  size_t q = begin;
  for (; q + 4 <= end; q += 4) {
    const Vec4 d2 = disc_block<kWalls, kDamp, kGravity, kEnergy>(u, q);
    big = select(d2 > big, d2, big);
  }
  double maxd2 = 0.0;
  for (int l = 0; l < 4; ++l) maxd2 = big[l] > maxd2 ? big[l] : maxd2;
  for (; q < end; ++q) {
    const double d2 = disc_row<kWalls, kDamp, kGravity, kEnergy>(u, q);
    maxd2 = d2 > maxd2 ? d2 : maxd2;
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

double discs_pass(const DiscUpdate& u, size_t b, size_t n, DiscVariant v) {
#define ROCKCUT_DISC(W, D)                                    \
  if (v.energy)                                               \
    return v.gravity ? disc_loop<W, D, true, true>(u, b, n)   \
                     : disc_loop<W, D, false, true>(u, b, n); \
  return v.gravity ? disc_loop<W, D, true, false>(u, b, n) : disc_loop<W, D, false, false>(u, b, n);
  if (v.walls) {
    if (v.damping) ROCKCUT_DISC(true, true)
    ROCKCUT_DISC(true, false)
  }
  if (v.damping) ROCKCUT_DISC(false, true)
  ROCKCUT_DISC(false, false)
#undef ROCKCUT_DISC
}

// The pair kernels' view of the discs. (MEM: 6 loads, 1 line stored a disc)
void pack(const DiscSource& s, DiscHot* out, size_t begin, size_t end) {
  const double* __restrict x = s.x;
  const double* __restrict y = s.y;
  const double* __restrict th = s.theta;
  const double* __restrict vx = s.vx;
  const double* __restrict vy = s.vy;
  const double* __restrict w = s.w;
  const double* __restrict r = s.r;
  DiscHot* __restrict h = out;
  for (size_t q = begin; q < end; ++q)
    h[q] = DiscHot{x[q], y[q], th[q], r[q], vx[q], vy[q], w[q], 0.0};
}

}  // namespace

#define ROCKCUT_STR2(x) #x
#define ROCKCUT_STR(x) ROCKCUT_STR2(x)
extern const KernelSet kSet = {
    ROCKCUT_STR(ROCKCUT_SIMD_NS), pack, contacts, contact_bonds, parallel_bonds, discs_pass};

}  // namespace rockcut::simd::ROCKCUT_SIMD_NS
