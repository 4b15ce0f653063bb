// rockcut: bonded-disc specimens made the way PFC2D makes them (docs/dev/model.md,
// "Specimen generation"): random placement at reduced radius, radius expansion to
// a target porosity, frictionless cycling to equilibrium, relaxation of the locked-in
// isotropic stress, floater elimination. Deterministic in the seed and independent
// of the thread count.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace rockcut {

struct Model;

enum class SpecimenShape : uint8_t { kRectangle = 0, kCircle = 1 };

// What to build. Lengths in metres, stresses in pascals.
// Particle stiffness of the generation cycles. A property of the packing, not of the
// rock: the packing a material was calibrated on must be the one its scenes build, so
// the generation does not follow the material's kn (which calibration changes).
inline constexpr double kGenerationKn = 4e10;  // [N/m]

struct SpecimenSpec {
  SpecimenShape shape = SpecimenShape::kRectangle;
  double x0 = 0.0, y0 = 0.0;            // lower-left corner (rectangle) or centre (circle) [m]
  double width = 0.05, height = 0.1;    // rectangle [m]
  double diameter = 0.05;               // circle [m]
  double rmin = 0.4e-3, rmax = 0.6e-3;  // radii uniform in [rmin, rmax] [m]
  double porosity = 0.16;               // target 2D porosity (void area / box area)
  double density = 2700.0;              // [kg/m^3]
  double kn = kGenerationKn;            // particle normal stiffness during generation [N/m]
  double stress_level = 2.0e6;          // locked-in isotropic stress to relax below [Pa]
  double ubf_ratio = 1e-3;              // mean unbalanced force / mean contact force to reach
  double gap_tol = 1e-4;                // near-contact gap, fraction of the mean radius
  int max_cycles = 12000;               // cap on all generation cycles together
};

// What was built, for the record.
struct SpecimenReport {
  size_t discs = 0;
  double porosity = 0.0;         // achieved, from the disc areas in the box
  double coordination = 0.0;     // mean contacts per disc (disc-disc, gap below tolerance)
  double residual_stress = 0.0;  // isotropic stress at the end [Pa]
  double ubf_ratio = 0.0;        // mean unbalanced force ratio at the end
  double rmin = 0.0, rmax = 0.0, rmean = 0.0;  // radii of the final discs [m]
  int cycles = 0;
  int floaters_grown = 0, floaters_removed = 0;
  double seconds = 0.0;
};

struct Specimen {
  SpecimenSpec spec;
  uint64_t seed = 0;
  std::vector<double> x, y, r;  // disc centres and radii [m]
  SpecimenReport report;
  size_t size() const { return x.size(); }
};

// Builds a specimen from the spec and the seed (same inputs, same bits).
Specimen make_specimen(const SpecimenSpec& spec, uint64_t seed);

// Text file with a versioned header, the spec, the report and one disc a line
// (%.17g, so a round trip is exact). Load validates every field and names the
// file and line on error.
void save_specimen(const Specimen& s, const std::string& path);
Specimen load_specimen(const std::string& path);

// A short human-readable summary (porosity, coordination, count, radii, stress).
std::string specimen_report(const Specimen& s);

// Adds the specimen's discs to a model with material index mat (thickness and
// density from the model's params / the material).
void add_specimen_discs(Model& m, const Specimen& s, uint16_t mat);

// Uniform double in [0, 1) from 53 random bits: the same on every standard library,
// unlike std::uniform_real_distribution.
double uniform01(uint64_t bits);

}  // namespace rockcut
