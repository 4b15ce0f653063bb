// rockcut: analytical cutting-force estimates to compare the DEM cut with
// (docs/dev/model.md, "Analytical cutting-force models", with the sources and
// caveats). SI units: stresses [Pa], lengths [m], angles [rad].
#pragma once

namespace rockcut {

// Mohr-Coulomb line through the uniaxial compressive and tensile states:
// UCS = 2c cos(phi)/(1 - sin phi), sigma_t = 2c cos(phi)/(1 + sin phi), hence
// c = sqrt(UCS sigma_t)/2 and sin(phi) = (UCS - sigma_t)/(UCS + sigma_t).
struct MohrCoulomb {
  double cohesion = 0;        // c = tau_s [Pa]
  double friction_angle = 0;  // phi_f [rad]
};
MohrCoulomb mohr_coulomb_from_ucs_tensile(double ucs, double sigma_t);

// Evans (1984), point-attack pick: F_c = 16 pi sigma_t^2 h^2 / (sigma_c cos^2(theta/2)) [N].
double evans_force(double sigma_t, double sigma_c, double h, double cone_angle);

// Goktan (1997): F_c = 4 pi sigma_t h^2 sin^2(theta/2 + psi) / cos(theta/2 + psi) [N],
// psi the rock-tool friction angle.
double goktan_force(double sigma_t, double h, double cone_angle, double tool_friction_angle);

// Nishimatsu (1972), plane-strain wedge of width w: F_c = 2/(n+1) tau_s h w cos(phi_f)
// / (1 - sin(phi_f - alpha + psi)), n = 11.3 - 0.18 alpha[deg] [N].
double nishimatsu_force(double tau_s, double h, double width, double rake,
                        double internal_friction_angle, double tool_friction_angle);

// One cutting case, as in the pick scene.
struct CuttingCase {
  double ucs = 0, sigma_t = 0;             // rock strengths [Pa]
  double cut_depth = 0.015;                // h [m]
  double cone_angle = 1.3089969389957472;  // theta [rad]
  double rake = 0.2181661564992912;        // front-flank rake alpha [rad] (12.5 deg)
  double tool_friction = 0.0;              // pick-rock friction coefficient mu; psi = atan(mu)
  double width = 0.020;                    // w [m]: Nishimatsu's wedge width, and the width
                                           // that turns the conical estimates into N per metre
};

struct ForceEstimates {
  MohrCoulomb mc;
  double evans = 0, goktan = 0, nishimatsu = 0;  // [N]
  double evans_per_m = 0, goktan_per_m = 0,
         nishimatsu_per_m = 0;  // F / w [N/m], vs the 2D F_c at t = 1 m
};
ForceEstimates cutting_force_estimates(const CuttingCase& c);

}  // namespace rockcut
