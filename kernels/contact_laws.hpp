// rockcut kernels: force-displacement laws of one contact, as small evaluators.
// Shared by the scalar and vector paths of the engine and by the tests. Forces are
// in the contact frame: n from disc A to disc B (or from wall to disc), t = (-n_y, n_x);
// fn > 0 is compression, fs is the component along t of the force on B.
#pragma once
#include <cmath>

namespace rockcut::kernels {

// Two particle stiffnesses in series (K = k_A k_B / (k_A + k_B)).
inline double series(double ka, double kb) { return ka * kb / (ka + kb); }

// Outcome of a bond check.
enum BreakKind : int { kIntact = 0, kTensileBreak = 1, kShearBreak = 2 };

// Frictional linear contact (no bond): normal spring, incremental shear spring,
// Coulomb slip. overlap > 0 in contact; dus the shear displacement increment of B
// relative to A along t over the step. Selects, not branches: the engine evaluates it
// in SIMD lanes. (FLOPS: ~6)
inline void linear_contact(double kn, double ks, double mu, double overlap, double dus, double& fn,
                           double& fs) {
  fn = kn * overlap;
  fs -= ks * dus;
  const double lim = mu * fn;
  fs = fs > lim ? lim : fs;
  fs = fs < -lim ? -lim : fs;
}

// Contact bond (PFC's linearcbond): tension allowed, no slip while intact.
// Tensile test first, as PFC: -fn >= tn breaks in tension and zeroes both forces;
// else |fs| >= ts breaks in shear and leaves a frictional contact if in overlap.
// Returns the break kind; fn_break/fs_break are the forces at the break (for the
// released energy). Branch-free, for SIMD lanes. (FLOPS: ~10)
inline int contact_bond(double kn, double ks, double mu, double tn, double ts, double overlap,
                        double dus, double& fn, double& fs, double& fn_break, double& fs_break) {
  fn = kn * overlap;
  fs -= ks * dus;
  fn_break = fn;
  fs_break = fs;
  // Bitwise & and |, not && and ||: every comparison is evaluated, so that the
  // compiler can turn them all into lane masks.
  const bool tensile = -fn >= tn;
  const bool shear = !tensile & (std::fabs(fs) >= ts);
  const double lim = mu * fn;
  const double slid = fs > lim ? lim : (fs < -lim ? -lim : fs);
  const bool gone = tensile | (shear & !(overlap > 0.0));
  fn = gone ? 0.0 : fn;
  fs = gone ? 0.0 : (shear ? slid : fs);
  return tensile ? kTensileBreak : (shear ? kShearBreak : kIntact);
}

// Strain energy stored in a contact's springs [J].
inline double spring_energy(double kn, double ks, double fn, double fs) {
  return 0.5 * fn * fn / kn + 0.5 * fs * fs / ks;
}

// Parallel bond geometry (Potyondy & Cundall 2004, 2D with thickness t).
struct ParallelBondGeom {
  double rbar, area, inertia;  // half-width [m], 2 rbar t [m^2], 2 rbar^3 t / 3 [m^4]
};
inline ParallelBondGeom parallel_bond_geom(double lambda, double ra, double rb, double t) {
  const double rbar = lambda * (ra < rb ? ra : rb);
  return {rbar, 2.0 * rbar * t, 2.0 * rbar * rbar * rbar * t / 3.0};
}

// What a parallel bond's law reads, fixed while it holds: its geometry and the products
// of its stiffnesses per area kbn, kbs [Pa/m] with its area and second moment. The
// engine derives them once per bond (at a rebuild), not every step.
struct ParallelBondConsts {
  double rbar, area, inertia;           // as ParallelBondGeom
  double kn_area, ks_area, kn_inertia;  // kbn A, kbs A [N/m], kbn I [N m]
};
inline ParallelBondConsts parallel_bond_consts(double lambda, double ra, double rb, double t,
                                               double kbn, double kbs) {
  const ParallelBondGeom g = parallel_bond_geom(lambda, ra, rb, t);
  return {g.rbar, g.area, g.inertia, kbn * g.area, kbs * g.area, kbn * g.inertia};
}

// Parallel bond increments over one step: dun the normal approach (compression +),
// dus the shear displacement of B along t, dtheta = (w_B - w_A) dt. Forces fbn
// (compression +), fbs, moment mb on B. Tensile stress = -fbn/A + |mb| rbar / I; shear
// stress = |fbs| / A (P&C 2004 eq. 9). Branch-free, for SIMD lanes. (FLOPS: ~14)
inline int parallel_bond(const ParallelBondConsts& c, double sigma_c, double tau_c, double dun,
                         double dus, double dtheta, double& fbn, double& fbs, double& mb) {
  fbn += c.kn_area * dun;
  fbs -= c.ks_area * dus;
  mb -= c.kn_inertia * dtheta;
  const double sigma = -fbn / c.area + std::fabs(mb) * c.rbar / c.inertia;
  const double tau = std::fabs(fbs) / c.area;
  return sigma >= sigma_c ? kTensileBreak : (tau >= tau_c ? kShearBreak : kIntact);
}

// Energy stored in a parallel bond [J].
inline double parallel_bond_energy(const ParallelBondConsts& c, double fbn, double fbs, double mb) {
  return 0.5 * fbn * fbn / c.kn_area + 0.5 * fbs * fbs / c.ks_area + 0.5 * mb * mb / c.kn_inertia;
}

}  // namespace rockcut::kernels
