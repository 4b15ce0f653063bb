// rockcut: the disc pass of a step (see step_kernels.hpp, KernelSet::discs) and the
// packing of the disc records. Compiled once per instruction set, like
// engine/step_kernels.cpp, into namespace rockcut::simd::ROCKCUT_SIMD_NS.
#include <cstdint>
#include <cstring>

#include "engine/lane_access.hpp"
#include "engine/state.hpp"
#include "kernels/motion.hpp"

namespace rockcut::simd::ROCKCUT_SIMD_NS {
namespace {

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
// disc order), onto f: its gravity and wall forces (fx, fy, t, 0). Its ends are lane q % 4
// of its block's offsets (DiscUpdate::start); the block's pads add -0.0, which changes no
// sum. Two ends a turn, one after the other (the same sum): a block's length is even.
ROCKCUT_LANE Vec4 add_ends(const DiscUpdate& u, size_t q, const Vec4& f0) {
  Vec4 f = f0;
  const double* __restrict ends = reinterpret_cast<const double*>(u.ends);
  const uint32_t* __restrict at = u.offsets;
  for (uint32_t a = u.start[q / 4] + uint32_t(q % 4); a < u.start[q / 4 + 1]; a += 8) {
    f += load<Vec4>(ends + at[a]);
    f += load<Vec4>(ends + at[a + 4]);
  }
  return f;
}

// The same for the four discs of block q / 4, as rows: one loop, four independent sums.
ROCKCUT_LANE void add_block_ends(const DiscUpdate& u, size_t q, Vec4& f0, Vec4& f1, Vec4& f2,
                                 Vec4& f3) {
  const double* __restrict ends = reinterpret_cast<const double*>(u.ends);
  const uint32_t* __restrict at = u.offsets + u.start[q / 4];
  const uint32_t* const last = u.offsets + u.start[q / 4 + 1];
  for (; at < last; at += 8) {
    f0 += load<Vec4>(ends + at[0]), f1 += load<Vec4>(ends + at[1]);
    f2 += load<Vec4>(ends + at[2]), f3 += load<Vec4>(ends + at[3]);
    f0 += load<Vec4>(ends + at[4]), f1 += load<Vec4>(ends + at[5]);
    f2 += load<Vec4>(ends + at[6]), f3 += load<Vec4>(ends + at[7]);
  }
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
  add_block_ends(u, q, fx, fy, ft, f3);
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
// the last rebuild (a max: the same whatever the grouping). begin is a block's first disc
// (a multiple of 4, as engine_step.cpp's share() gives): the plan is laid out by blocks.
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

}  // namespace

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

}  // namespace rockcut::simd::ROCKCUT_SIMD_NS
