// rockcut: analytical cutting forces (Evans 1984, Goktan 1997, Nishimatsu 1972).
#include "analysis/analytical.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace rockcut {
namespace {

constexpr double kPi = 3.14159265358979323846;

void require(bool ok, const char* fn, const char* key, double v, const char* why) {
  if (ok) return;
  std::ostringstream s;
  s << fn << ": " << key << " = " << v << " " << why;
  throw std::runtime_error(s.str());
}

}  // namespace

MohrCoulomb mohr_coulomb_from_ucs_tensile(double ucs, double sigma_t) {
  require(ucs > 0, "mohr_coulomb", "ucs", ucs, "Pa must be > 0");
  require(sigma_t > 0 && sigma_t < ucs, "mohr_coulomb", "sigma_t", sigma_t,
          "Pa must be in (0, ucs)");
  return {0.5 * std::sqrt(ucs * sigma_t), std::asin((ucs - sigma_t) / (ucs + sigma_t))};
}

double evans_force(double sigma_t, double sigma_c, double h, double cone_angle) {
  require(sigma_t > 0, "evans_force", "sigma_t", sigma_t, "Pa must be > 0");
  require(sigma_c > 0, "evans_force", "sigma_c", sigma_c, "Pa must be > 0");
  require(h > 0, "evans_force", "h", h, "m must be > 0");
  require(cone_angle > 0 && cone_angle < kPi, "evans_force", "cone_angle", cone_angle,
          "rad is outside (0, pi)");
  const double c = std::cos(0.5 * cone_angle);
  return 16.0 * kPi * sigma_t * sigma_t * h * h / (sigma_c * c * c);
}

double goktan_force(double sigma_t, double h, double cone_angle, double tool_friction_angle) {
  require(sigma_t > 0, "goktan_force", "sigma_t", sigma_t, "Pa must be > 0");
  require(h > 0, "goktan_force", "h", h, "m must be > 0");
  const double a = 0.5 * cone_angle + tool_friction_angle;
  require(a > 0 && a < 0.5 * kPi, "goktan_force", "cone_angle/2 + friction angle", a,
          "rad is outside (0, pi/2)");
  const double s = std::sin(a);
  return 4.0 * kPi * sigma_t * h * h * s * s / std::cos(a);
}

double nishimatsu_force(double tau_s, double h, double width, double rake,
                        double internal_friction_angle, double tool_friction_angle) {
  require(tau_s > 0, "nishimatsu_force", "tau_s", tau_s, "Pa must be > 0");
  require(h > 0, "nishimatsu_force", "h", h, "m must be > 0");
  require(width > 0, "nishimatsu_force", "width", width, "m must be > 0");
  const double n = 11.3 - 0.18 * rake * 180.0 / kPi;  // Nishimatsu's fit, rake in degrees
  require(n > 0, "nishimatsu_force", "rake", rake, "rad makes the stress exponent n <= 0");
  const double s = std::sin(internal_friction_angle - rake + tool_friction_angle);
  require(s < 1.0, "nishimatsu_force", "phi_f - alpha + psi",
          internal_friction_angle - rake + tool_friction_angle,
          "rad makes the denominator 1 - sin(...) vanish");
  return 2.0 / (n + 1.0) * tau_s * h * width * std::cos(internal_friction_angle) / (1.0 - s);
}

ForceEstimates cutting_force_estimates(const CuttingCase& c) {
  require(c.tool_friction >= 0, "cutting_force_estimates", "tool_friction", c.tool_friction,
          "must be >= 0");
  require(c.width > 0, "cutting_force_estimates", "width", c.width, "m must be > 0");
  ForceEstimates e;
  e.mc = mohr_coulomb_from_ucs_tensile(c.ucs, c.sigma_t);
  const double psi = std::atan(c.tool_friction);
  e.evans = evans_force(c.sigma_t, c.ucs, c.cut_depth, c.cone_angle);
  e.goktan = goktan_force(c.sigma_t, c.cut_depth, c.cone_angle, psi);
  e.nishimatsu =
      nishimatsu_force(e.mc.cohesion, c.cut_depth, c.width, c.rake, e.mc.friction_angle, psi);
  e.evans_per_m = e.evans / c.width;
  e.goktan_per_m = e.goktan / c.width;
  e.nishimatsu_per_m = e.nishimatsu / c.width;
  return e;
}

}  // namespace rockcut
