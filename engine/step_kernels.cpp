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
#include "engine/lane_access.hpp"
#include "engine/state.hpp"
#include "kernels/contact_laws.hpp"
#include "kernels/lanes.hpp"

#ifndef ROCKCUT_SIMD_NS
#error "compile with -DROCKCUT_SIMD_NS=<isa>"
#endif

namespace rockcut::simd::ROCKCUT_SIMD_NS {
namespace {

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
// gather: {-f, ti} on i, {+f, tj} on j (adding -f is subtracting f, bit for bit). The force
// is stored twice on purpose: a copy from the ends after each batch was tried, and the cut
// runs a batch a step, so the copy became one more pass over the pairs every step.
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

// The record at offset `at` (PairArrays::i, j: doubles from the first record).
ROCKCUT_LANE const DiscHot& record(const DiscHot* h, uint32_t at) {
  return *reinterpret_cast<const DiscHot*>(reinterpret_cast<const double*>(h) + at);
}
ROCKCUT_LANE const Vec4* halves(const DiscHot* h, uint32_t at) {
  return reinterpret_cast<const Vec4*>(reinterpret_cast<const double*>(h) + at);
}

// Positions and radii only (the first half of each record): enough to tell whether the
// lanes' discs are near.
ROCKCUT_LANE void places(const DiscHot* h, const uint32_t* idx, double& x, double& y, double& r) {
  const DiscHot& d = record(h, *idx);
  x = d.x, y = d.y, r = d.r;
}
ROCKCUT_LANE void places(const DiscHot* h, const uint32_t* idx, Vec4& x, Vec4& y, Vec4& r) {
  const Vec4* a0 = halves(h, idx[0]);
  const Vec4* a1 = halves(h, idx[1]);
  const Vec4* a2 = halves(h, idx[2]);
  const Vec4* a3 = halves(h, idx[3]);
  const Vec4 t0 = __builtin_shufflevector(a0[0], a1[0], 0, 4, 2, 6);  // x0 x1 th0 th1
  const Vec4 t1 = __builtin_shufflevector(a0[0], a1[0], 1, 5, 3, 7);  // y0 y1 r0 r1
  const Vec4 t2 = __builtin_shufflevector(a2[0], a3[0], 0, 4, 2, 6);
  const Vec4 t3 = __builtin_shufflevector(a2[0], a3[0], 1, 5, 3, 7);
  x = __builtin_shufflevector(t0, t2, 0, 1, 4, 5);
  y = __builtin_shufflevector(t1, t3, 0, 1, 4, 5);
  r = __builtin_shufflevector(t1, t3, 2, 3, 6, 7);
}

// The discs of the lanes, at record offsets idx[0 .. width), from their packed records.
ROCKCUT_LANE void discs(const DiscHot* h, const uint32_t* idx, double& x, double& y, double& vx,
                        double& vy, double& w, double& r) {
  places(h, idx, x, y, r);
  const DiscHot& d = record(h, *idx);
  vx = d.vx, vy = d.vy, w = d.w;
}
ROCKCUT_LANE void discs(const DiscHot* h, const uint32_t* idx, Vec4& x, Vec4& y, Vec4& vx, Vec4& vy,
                        Vec4& w, Vec4& r) {
  // Two aligned loads a disc (the records are 64-byte aligned): (x, y, theta, r) and
  // (vx, vy, w, 0), then a transpose of each four.
  places(h, idx, x, y, r);
  const Vec4* a0 = halves(h, idx[0]);
  const Vec4* a1 = halves(h, idx[1]);
  const Vec4* a2 = halves(h, idx[2]);
  const Vec4* a3 = halves(h, idx[3]);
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

// The lanes' squared centre distances and radius sums, from the positions alone: the
// contact kernel's test for a block with no near pair, before any square root.
template <class T>
struct Reach {
  T d2, rsum;
};
template <class T>
ROCKCUT_LANE Reach<T> reach(const DiscHot* h, const uint32_t* i, const uint32_t* j) {
  T xi, yi, ri, xj, yj, rj;
  places(h, i, xi, yi, ri);
  places(h, j, xj, yj, rj);
  const T dx = xj - xi, dy = yj - yi;
  return {dx * dx + dy * dy, ri + rj};
}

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
    T kn, ks, mu, cn, cs;
    law_of<T, kOneMat>(law, k, kn, ks, mu);
    const T fs_old = load<T>(p.fs + k);
    // Most unbonded pairs of a bonded rock are skin neighbours, apart: a block with no near
    // lane stores what the law gives it (no force, idle; a shear spring let go releases its
    // energy) without evaluating it, or even its square root (the test is geom's d2 < rsum^2).
    const Reach<T> near = reach<T>(d.hot, p.i + k, p.j + k);
    if (!any(near.d2 < near.rsum * near.rsum)) {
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
    const Geom<T> g = geom<T>(d.hot, p.i + k, p.j + k);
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
//
// The block of every lane: what each lane's law gives, dead, breaking or intact.
// Returns the lanes that broke.
template <class T, bool kOneMat, bool kViscous, bool kEnergy>
ROCKCUT_LANE int64_t contact_bond_block(const DiscArrays& d, const PairArrays& p,
                                        const PairLaw& law, const PairEnergy& en, size_t k) {
  const double dt = law.dt;
  const Geom<T> g = geom<T>(d.hot, p.i + k, p.j + k);
  T kn, ks, mu, cn, cs;
  law_of<T, kOneMat>(law, k, kn, ks, mu);
  dashpots<T, kViscous>(law, k, cn, cs);
  const T tn = load<T>(law.tn + k), fs_old = load<T>(p.fs + k);
  const Mask<T> dead = tn != tn;
  T fn = load<T>(p.fn + k), fs = fs_old, fnb, fsb;
  Mask<T> tensile, shear;
  kernels::contact_bond(kn, ks, mu, tn, load<T>(law.ts + k), g.overlap, g.vs * dt, fn, fs, fnb, fsb,
                        tensile, shear);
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
  const int64_t n = count(broke);
  if (n) store_kind(p.broke + k, tensile, shear);
  if (kEnergy) {
    store(en.friction + k, select(dead, u.friction, T{}));
    if (kViscous)
      store(en.viscous + k, select(dead, u.viscous, (cn * vn * vn + cs * g.vs * g.vs) * dt));
  }
  return n;
}

// Four lanes of intact bonds, none breaking: contact_bond_block's expressions with no lane
// dead, broken or sliding, so the same bits. It tests the break before storing anything and
// returns false where a lane is dead or would break, for the full block to run instead:
// the common block then keeps no second law's values (which spilled registers).
template <bool kOneMat, bool kViscous, bool kEnergy>
ROCKCUT_LANE bool intact_bond_block(const DiscArrays& d, const PairArrays& p, const PairLaw& law,
                                    const PairEnergy& en, size_t k) {
  using T = Vec4;
  const double dt = law.dt;
  const Geom<T> g = geom<T>(d.hot, p.i + k, p.j + k);
  T kn, ks, mu, cn, cs;
  law_of<T, kOneMat>(law, k, kn, ks, mu);
  const T tn = load<T>(law.tn + k);
  T fn, fs = load<T>(p.fs + k);
  Mask<T> tensile, shear;
  kernels::contact_bond_trial(kn, ks, tn, load<T>(law.ts + k), g.overlap, g.vs * dt, fn, fs,
                              tensile, shear);
  if (any(kernels::either(kernels::either(tensile, shear), tn != tn))) return false;
  dashpots<T, kViscous>(law, k, cn, cs);
  T ftn = fn + 0.0, fts = fs + 0.0;
  const T vn = g.dvx * g.nx + g.dvy * g.ny;
  if (kViscous) {
    ftn -= cn * vn;
    fts -= cs * g.vs;
  }
  store(p.fn + k, fn);
  store(p.fs + k, fs);
  store_ends(p, k, ftn * g.nx + fts * -g.ny, ftn * g.ny + fts * g.nx, -g.ai * fts,
             -g.aj * fts + 0.0);
  store_bytes(p.state + k, lane_bytes<kPairTouching, kPairTouching>(Mask<T>{}));
  if (kEnergy) {
    store(en.friction + k, T{});
    if (kViscous) store(en.viscous + k, (cn * vn * vn + cs * g.vs * g.vs) * dt);
  }
  return true;
}

// The full block out of line: rare, and inlined it would share the common block's registers.
// Its arguments are copies: the loop's local views then never have their address taken, so
// the compiler keeps the law's constants hoisted out of the loop instead of reloading them
// after every call.
template <bool kOneMat, bool kViscous, bool kEnergy>
__attribute__((noinline)) int64_t full_bond_block(DiscArrays d, PairArrays p, PairLaw law,
                                                  PairEnergy en, size_t k) {
  return contact_bond_block<Vec4, kOneMat, kViscous, kEnergy>(d, p, law, en, k);
}

template <bool kOneMat, bool kViscous, bool kEnergy>
size_t contact_bond_loop(const DiscArrays& d_in, const PairArrays& p_in, const PairLaw& law_in,
                         const PairEnergy& en_in, size_t begin, size_t end) {
  const DiscArrays d = d_in;
  const PairArrays p = p_in;
  const PairLaw law = law_in;
  const PairEnergy en = en_in;
  int64_t broken = 0;
  size_t k = begin;
  for (; k + 4 <= end; k += 4)
    if (!intact_bond_block<kOneMat, kViscous, kEnergy>(d, p, law, en, k))
      broken += full_bond_block<kOneMat, kViscous, kEnergy>(d, p, law, en, k);
  for (; k < end; ++k)
    broken += contact_bond_block<double, kOneMat, kViscous, kEnergy>(d, p, law, en, k);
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

}  // namespace

#define ROCKCUT_STR2(x) #x
#define ROCKCUT_STR(x) ROCKCUT_STR2(x)
extern const KernelSet kSet = {
    ROCKCUT_STR(ROCKCUT_SIMD_NS), pack, contacts, contact_bonds, parallel_bonds, discs_pass};

}  // namespace rockcut::simd::ROCKCUT_SIMD_NS
