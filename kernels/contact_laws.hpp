// rockcut kernels: force-displacement laws of one contact, as small evaluators.
// Shared by the scalar and vector paths of the engine and by the tests: each law is a
// template over the number type, double (one contact) or Vec4 (four contacts in SIMD
// lanes, kernels/lanes.hpp), with selects instead of branches. Forces are in the contact
// frame: n from disc A to disc B (or from wall to disc), t = (-n_y, n_x); fn > 0 is
// compression, fs is the component along t of the force on B.
#pragma once
#include <cmath>

#include "kernels/lanes.hpp"

namespace rockcut::kernels {

// Two particle stiffnesses in series (K = k_A k_B / (k_A + k_B)).
static inline __attribute__((always_inline)) double series(double ka, double kb) {
  return ka * kb / (ka + kb);
}

// Outcome of a bond check.
enum BreakKind : int { kIntact = 0, kTensileBreak = 1, kShearBreak = 2 };

// Frictional linear contact (no bond): normal spring, incremental shear spring,
// Coulomb slip. overlap > 0 in contact; dus the shear displacement increment of B
// relative to A along t over the step. (FLOPS: ~6)
template <class T>
static inline __attribute__((always_inline)) void linear_contact(T kn, T ks, T mu, T overlap, T dus,
                                                                 T& fn, T& fs) {
  fn = kn * overlap;
  fs -= ks * dus;
  const T lim = mu * fn;
  fs = select(fs > lim, lim, fs);
  fs = select(fs < -lim, -lim, fs);
}

// Contact bond (PFC's linearcbond): tension allowed, no slip while intact.
// A contact bond's springs this step and its break test, tensile first as PFC: what an
// intact bond carries (the engine's common block stores these where no lane breaks).
template <class T>
static inline __attribute__((always_inline)) void contact_bond_trial(T kn, T ks, T tn, T ts,
                                                                     T overlap, T dus, T& fn, T& fs,
                                                                     Mask<T>& tensile,
                                                                     Mask<T>& shear) {
  fn = kn * overlap;
  fs -= ks * dus;
  tensile = -fn >= tn;
  shear = both(negate(tensile), abs_of(fs) >= ts);
}

// Tensile test first, as PFC: -fn >= tn breaks in tension and zeroes both forces;
// else |fs| >= ts breaks in shear and leaves a frictional contact if in overlap.
// fn_break/fs_break are the forces at the break (for the released energy); tensile and
// shear say which break happened. (FLOPS: ~10)
template <class T>
static inline __attribute__((always_inline)) void contact_bond(T kn, T ks, T mu, T tn, T ts,
                                                               T overlap, T dus, T& fn, T& fs,
                                                               T& fn_break, T& fs_break,
                                                               Mask<T>& tensile, Mask<T>& shear) {
  contact_bond_trial(kn, ks, tn, ts, overlap, dus, fn, fs, tensile, shear);
  fn_break = fn;
  fs_break = fs;
  const T lim = mu * fn;
  const T slid = select(fs > lim, lim, select(fs < -lim, -lim, fs));
  const Mask<T> gone = either(tensile, both(shear, negate(overlap > T{})));
  fn = select(gone, T{}, fn);
  fs = select(gone, T{}, select(shear, slid, fs));
}

// The break kind of a scalar contact bond or parallel bond check.
static inline __attribute__((always_inline)) int break_kind(bool tensile, bool shear) {
  return tensile ? kTensileBreak : (shear ? kShearBreak : kIntact);
}

// Strain energy stored in a contact's springs [J].
template <class T>
static inline __attribute__((always_inline)) T spring_energy(T kn, T ks, T fn, T fs) {
  return 0.5 * fn * fn / kn + 0.5 * fs * fs / ks;
}

// Parallel bond geometry (Potyondy & Cundall 2004, 2D with thickness t).
struct ParallelBondGeom {
  double rbar, area, inertia;  // half-width [m], 2 rbar t [m^2], 2 rbar^3 t / 3 [m^4]
};
static inline __attribute__((always_inline)) ParallelBondGeom parallel_bond_geom(double lambda,
                                                                                 double ra,
                                                                                 double rb,
                                                                                 double t) {
  const double rbar = lambda * (ra < rb ? ra : rb);
  return {rbar, 2.0 * rbar * t, 2.0 * rbar * rbar * rbar * t / 3.0};
}

// What a parallel bond's law reads, fixed while it holds: its geometry and the products
// of its stiffnesses per area kbn, kbs [Pa/m] with its area and second moment. The
// engine derives them once per bond (at a rebuild), not every step.
template <class T>
struct ParallelBondConstsOf {
  T rbar, area, inertia;           // as ParallelBondGeom
  T kn_area, ks_area, kn_inertia;  // kbn A, kbs A [N/m], kbn I [N m]
};
using ParallelBondConsts = ParallelBondConstsOf<double>;

static inline __attribute__((always_inline)) ParallelBondConsts parallel_bond_consts(
    double lambda, double ra, double rb, double t, double kbn, double kbs) {
  const ParallelBondGeom g = parallel_bond_geom(lambda, ra, rb, t);
  return {g.rbar, g.area, g.inertia, kbn * g.area, kbs * g.area, kbn * g.inertia};
}

// Parallel bond increments over one step: dun the normal approach (compression +),
// dus the shear displacement of B along t, dtheta = (w_B - w_A) dt. Forces fbn
// (compression +), fbs, moment mb on B. Tensile stress = -fbn/A + |mb| rbar / I; shear
// stress = |fbs| / A (P&C 2004 eq. 9); tensile and shear say which limit was reached.
// (FLOPS: ~14)
template <class T>
static inline __attribute__((always_inline)) void parallel_bond(const ParallelBondConstsOf<T>& c,
                                                                T sigma_c, T tau_c, T dun, T dus,
                                                                T dtheta, T& fbn, T& fbs, T& mb,
                                                                Mask<T>& tensile, Mask<T>& shear) {
  fbn += c.kn_area * dun;
  fbs -= c.ks_area * dus;
  mb -= c.kn_inertia * dtheta;
  const T sigma = -fbn / c.area + abs_of(mb) * c.rbar / c.inertia;
  const T tau = abs_of(fbs) / c.area;
  tensile = sigma >= sigma_c;
  shear = both(negate(tensile), tau >= tau_c);
}

// Energy stored in a parallel bond [J].
template <class T>
static inline __attribute__((always_inline)) T parallel_bond_energy(
    const ParallelBondConstsOf<T>& c, T fbn, T fbs, T mb) {
  return 0.5 * fbn * fbn / c.kn_area + 0.5 * fbs * fbs / c.ks_area + 0.5 * mb * mb / c.kn_inertia;
}

}  // namespace rockcut::kernels
