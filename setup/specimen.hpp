// rockcut: bonded-disc specimens made the way PFC2D makes them (docs/dev/model.md,
// "Specimen generation"): random placement at reduced radius, radius expansion to
// a target porosity, frictionless cycling to equilibrium, relaxation of the locked-in
// isotropic stress, floater elimination. Deterministic in the seed and independent
// of the thread count.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "io/progress.hpp"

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
  // The ratio when the cycling last stopped (before the final floater pass, which grows and
  // removes discs without cycling), and whether that cycling stopped at its cycle cap
  // (1) or at the target (0); -1 where a specimen file predates them.
  double ubf_cycled = -1.0;
  int cycling_capped = -1;
  double rmin = 0.0, rmax = 0.0, rmean = 0.0;  // radii of the final discs [m]
  int cycles = 0;
  int floaters_grown = 0, floaters_removed = 0;
  double seconds = 0.0;
};

struct Specimen {
  SpecimenSpec spec;
  uint64_t seed = 0;
  uint64_t recipe_hash = 0;     // as read from a file (0: none, a version-1 file)
  std::vector<double> x, y, r;  // disc centres and radii [m]
  SpecimenReport report;
  size_t size() const { return x.size(); }
};

// Builds a specimen from the spec and the seed (same inputs, same bits). With progress
// (not null) a progress line shows the generation's cycles on progress->out.
Specimen make_specimen(const SpecimenSpec& spec, uint64_t seed,
                       const ProgressOptions* progress = nullptr);

// What a spec will build, estimated before building: discs from the solid area over the
// mean disc area, memory at kBytesPerDisc (the model's discs, pair list and bonds, the
// engine's scratch, a checkpoint's buffer; docs/user/calibration.md).
struct SpecimenEstimate {
  double discs = 0;
  double bytes = 0;
};
inline constexpr double kBytesPerDisc = 1000.0;
SpecimenEstimate estimate_specimen(const SpecimenSpec& spec);
// The default limit on the discs of one specimen (--max-discs of run, sweep and
// calibrate): ~1 GB of memory and days of cutting; a user who means it raises it.
inline constexpr double kDefaultMaxDiscs = 1e6;
// "" when the estimate is within max_discs, else what is wrong in words (the estimate,
// its memory and the limit), for the caller to add how to raise the limit.
std::string specimen_size_problem(const SpecimenSpec& spec, double max_discs);
// The estimate in words: "about 1.2 million discs (about 1.2 GB of memory)".
std::string describe_estimate(double discs, double bytes);

// Text file with a versioned header, the spec, the report, a hash of the recipe, one
// disc a line (%.17g, so a round trip is exact) and a hash of the disc lines
// (setup/specimen_file.cpp). Save writes it atomically. Load refuses, naming the file,
// the line and the field, anything but what save writes: unknown or repeated keys, a
// count the file cannot hold or does not hold, a line that is not three numbers, disc
// lines that do not match their hash, and what check_specimen refuses.
void save_specimen(const Specimen& s, const std::string& path);
Specimen load_specimen(const std::string& path);
// The file's text, and the specimen from it (path names it in messages).
std::string specimen_text(const Specimen& s);
Specimen parse_specimen(const std::string& text, const std::string& path);
// Throws (naming `where`) unless the discs are what the spec could have made: finite
// positions inside the box (a wall overlap of half a radius allowed), radii in
// [rmin / 2, 2.6 rmax], a porosity within 0.08 of the target.
void check_specimen(const Specimen& s, const std::string& where);
// Hash of everything that decides a generation: the spec, the seed, the generator's version.
uint64_t specimen_recipe_hash(const SpecimenSpec& spec, uint64_t seed);
// A cache on disk stands in for make_specimen(spec, seed) only if it loads and its recipe
// hash is this spec's and seed's. Otherwise false, with why (naming the file) in words.
bool load_specimen_cache(const std::string& path, const SpecimenSpec& spec, uint64_t seed,
                         Specimen& out, std::string& why);
// The specimen of (spec, seed) through the cache file path ("" for none): loaded if it
// stands in (load_specimen_cache), else generated and saved there, saying on stderr why
// a cache on disk was not used. A file at path that is not a specimen file is refused
// (never overwritten).
Specimen specimen_from_cache(const std::string& path, const SpecimenSpec& spec, uint64_t seed,
                             const ProgressOptions* progress = nullptr);

// A short human-readable summary (porosity, coordination, count, radii, stress).
std::string specimen_report(const Specimen& s);

// Whether the packing reached its equilibrium target (unbalanced-force ratio below
// spec.ubf_ratio at the end), and in words why not.
bool specimen_in_equilibrium(const Specimen& s);
std::string specimen_equilibrium_note(const Specimen& s);

// Adds the specimen's discs to a model with material index mat (thickness and
// density from the model's params / the material).
void add_specimen_discs(Model& m, const Specimen& s, uint16_t mat);

// Uniform double in [0, 1) from 53 random bits: the same on every standard library,
// unlike std::uniform_real_distribution.
double uniform01(uint64_t bits);

}  // namespace rockcut
