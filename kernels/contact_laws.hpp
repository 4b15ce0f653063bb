// rockcut kernels: force-displacement laws of one contact, as small evaluators.
// Shared by the scalar and vector paths of the engine and by the tests. Forces are
// in the contact frame: n from disc A to disc B (or from wall to disc), t = (-n_y, n_x);
// fn > 0 is compression, fs is the component along t of the force on B.
#pragma once
#include <cmath>

namespace rockcut::kernels {

// Two particle stiffnesses in series (MODEL.md: K = k_A k_B / (k_A + k_B)).
inline double series(double ka, double kb) { return ka * kb / (ka + kb); }

// Outcome of a bond check.
enum BreakKind : int { kIntact = 0, kTensileBreak = 1, kShearBreak = 2 };

// Frictional linear contact (no bond): normal spring, incremental shear spring,
// Coulomb slip. overlap > 0 in contact; dus the shear displacement increment of B
// relative to A along t over the step. (FLOPS: ~6)
inline void linear_contact(double kn, double ks, double mu, double overlap, double dus, double& fn,
                           double& fs) {
  fn = kn * overlap;
  fs -= ks * dus;
  const double lim = mu * fn;
  if (fs > lim) fs = lim;
  if (fs < -lim) fs = -lim;
}

// Contact bond (PFC's linearcbond): tension allowed, no slip while intact.
// Tensile test first, as PFC: -fn >= tn breaks in tension and zeroes both forces;
// else |fs| >= ts breaks in shear and leaves a frictional contact if in overlap.
// Returns the break kind; fn_break/fs_break are the forces at the break (for the
// released energy).
inline int contact_bond(double kn, double ks, double mu, double tn, double ts, double overlap,
                        double dus, double& fn, double& fs, double& fn_break, double& fs_break) {
  fn = kn * overlap;
  fs -= ks * dus;
  fn_break = fn;
  fs_break = fs;
  if (-fn >= tn) {
    fn = 0.0;
    fs = 0.0;
    return kTensileBreak;
  }
  if (std::fabs(fs) >= ts) {
    if (overlap > 0.0) {
      const double lim = mu * fn;
      fs = fs > lim ? lim : (fs < -lim ? -lim : fs);
    } else {
      fn = 0.0;
      fs = 0.0;
    }
    return kShearBreak;
  }
  return kIntact;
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

// Parallel bond increments over one step: dun the normal approach (compression +),
// dus the shear displacement of B along t, dtheta = (w_B - w_A) dt. kbn, kbs are
// stiffnesses per unit area [Pa/m]. Forces fbn (compression +), fbs, moment mb on B.
// Tensile stress = -fbn/A + |mb| rbar / I; shear stress = |fbs| / A (P&C 2004 eq. 9).
inline int parallel_bond(const ParallelBondGeom& g, double kbn, double kbs, double sigma_c,
                         double tau_c, double dun, double dus, double dtheta, double& fbn,
                         double& fbs, double& mb) {
  fbn += kbn * g.area * dun;
  fbs -= kbs * g.area * dus;
  mb -= kbn * g.inertia * dtheta;
  const double sigma = -fbn / g.area + std::fabs(mb) * g.rbar / g.inertia;
  const double tau = std::fabs(fbs) / g.area;
  if (sigma >= sigma_c) return kTensileBreak;
  if (tau >= tau_c) return kShearBreak;
  return kIntact;
}

// Energy stored in a parallel bond [J].
inline double parallel_bond_energy(const ParallelBondGeom& g, double kbn, double kbs, double fbn,
                                   double fbs, double mb) {
  return 0.5 * fbn * fbn / (kbn * g.area) + 0.5 * fbs * fbs / (kbs * g.area) +
         0.5 * mb * mb / (kbn * g.inertia);
}

}  // namespace rockcut::kernels
