// rockcut calibrate (--rock rockN | --ucs-MPa U --tensile-MPa T --E-GPa E --poisson NU)
//                   [--name NAME] [--out-dir DIR] [--seeds 1,...,8] [--friction MU]
//                   [--ts-tn-max B] [--bond contact|parallel] [--pb-lambda L]
//                   [--rmin-mm R --rmax-mm R] [--threads N] [--max-discs N]
//                   [--held-out-seeds 11,12,...]
// rockcut calibrate --check MATERIAL --held-out-seeds 11,12,... [--seeds 1,...,N] [--out-dir DIR]
// Finds the micro parameters that reproduce a target with a bounded number of lab
// runs; writes DIR/NAME.toml (loadable by scenes as material = "NAME") and
// DIR/NAME-calibration.md; with --held-out-seeds also DIR/NAME-heldout.md, the fitted
// material's UCS and Brazilian tests on those seeds (--check: of a material file, with
// no fit; --seeds then names the seeds it was fitted on). The arguments (NAME a plain file name,
// DIR a folder it can write, --rock or the four targets, the specimens' size) are checked before
// any run.
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>

#include "drivers/calibrate.hpp"
#include "drivers/heldout.hpp"
#include "io/atomic_file.hpp"
#include "io/config.hpp"
#include "setup/material_io.hpp"
#include "studies/paper_reference.hpp"
#include "tools/commands.hpp"

namespace rockcut::tools {
namespace {

struct CalArgs {
  std::string rock, name, out_dir = "materials";
  double ucs = 0, tensile = 0, E = 0, nu = -1;
  std::vector<uint64_t> seeds = CalibrationOptions{}.seeds, held_out;
  bool seeds_given = false;  // --check without --seeds: 1 ... N, N the file's calibration.seeds
  std::string check;         // a material to check on held_out seeds, without fitting
  bool quiet = false;
  double friction = 0.5, ratio_max = 4.0, pb_lambda = 1.0, rmin_mm = 0, rmax_mm = 0;
  std::string bond = "contact";
  int threads = 0;
  double max_discs = kDefaultMaxDiscs;
};

// A material name is a file name in --out-dir: nothing that leaves it or hides.
void check_name(const std::string& n) {
  const bool ok =
      !n.empty() && n.size() <= 100 && n[0] != '.' && n[0] != '-' &&
      std::all_of(n.begin(), n.end(), [](char c) {
        return std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.';
      });
  if (!ok)
    throw ConfigError("--name '" + n +
                      "': a material name is a file name in --out-dir: letters, digits, '-', "
                      "'_' and '.', not starting with '.' or '-' (no '/')");
}

// The output folder exists (or is made now) and takes files: found before any lab run.
void check_out_dir(const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    throw ConfigError("--out-dir '" + dir + "': exists and is not a folder");
  fs::create_directories(dir, ec);
  if (ec) throw ConfigError("--out-dir '" + dir + "': cannot create it: " + ec.message());
  if (::access(dir.c_str(), W_OK | X_OK) != 0)
    throw ConfigError("--out-dir '" + dir + "': cannot write into it: " + std::strerror(errno));
}

// Runs the held-out check and writes DIR/NAME-heldout.md; prints one line.
void held_out_report(const Material& m, const CalibrationTarget& t, const CalibrationOptions& o,
                     const CalArgs& a, const std::string& name) {
  const HeldOutResult h = held_out_check(m, t, o, a.held_out, a.seeds);
  const std::string path = a.out_dir + "/" + name + "-heldout.md";
  write_file_atomic(path, held_out_markdown(h, name, a.seeds));
  std::printf(
      "held-out %s on %zu seeds: UCS %+.1f %%, tensile %+.1f %%, E %+.1f %%, nu %+.3f; %s (%s)\n",
      name.c_str(), h.seeds.size(), 100 * h.props[0].error, 100 * h.props[1].error,
      100 * h.props[2].error, h.props[3].error,
      h.met ? "all within tolerance" : "NOT all within tolerance", path.c_str());
}

// --check: a material file's held-out means against the targets its [calibration] names.
int check_cmd(const CalArgs& a) {
  if (a.held_out.empty()) throw ConfigError("--check " + a.check + ": give --held-out-seeds");
  // The fit's options would be ignored here: refused, so that none is taken as applied.
  const CalArgs fit_defaults;
  const bool fit_option = !a.rock.empty() || a.ucs != 0 || a.tensile != 0 || a.E != 0 ||
                          a.nu != -1 || !a.name.empty() || a.friction != fit_defaults.friction ||
                          a.ratio_max != fit_defaults.ratio_max || a.bond != fit_defaults.bond ||
                          a.pb_lambda != fit_defaults.pb_lambda || a.rmin_mm != 0 ||
                          a.rmax_mm != 0 || a.max_discs != fit_defaults.max_discs;
  if (fit_option)
    throw ConfigError("--check " + a.check +
                      ": checks a material as its file stands (targets from its [calibration]); "
                      "--rock, --name, the targets and the fit's options (--friction, --ts-tn-max, "
                      "--bond, --pb-lambda, --rmin-mm, --rmax-mm, --max-discs) are for a fit");
  // A path (a '/' or a .toml name) as given; a bare name where materials are found.
  const bool is_path = a.check.find('/') != std::string::npos ||
                       (a.check.size() > 5 && a.check.compare(a.check.size() - 5, 5, ".toml") == 0);
  const std::string path = is_path ? a.check : find_material(a.check);
  SpecimenSpec spec;
  CalibrationRecord rec;
  const Material m = load_material(path, &spec, &rec);
  if (!rec.present)
    throw ConfigError("--check " + path + ": the file has no [calibration] table with targets");
  const CalibrationTarget t{rec.target_ucs_MPa * 1e6, rec.target_tensile_MPa * 1e6,
                            rec.target_E_GPa * 1e9, rec.target_poisson};
  CalibrationOptions o = calibration_defaults();
  o.ucs_spec = spec;
  o.ucs_spec.shape = SpecimenShape::kRectangle;
  o.brazilian_spec = spec;
  o.brazilian_spec.shape = SpecimenShape::kCircle;
  if (rec.platen_speed_m_per_s > 0) o.lab.platen_speed = rec.platen_speed_m_per_s;
  if (a.threads > 0) o.threads = a.threads;
  check_out_dir(a.out_dir);
  std::string name = std::filesystem::path(path).stem().string();
  // A fit records how many seeds it used, and a fit without --seeds takes 1 ... N.
  CalArgs b = a;
  if (!a.seeds_given && rec.seeds > 0) {
    b.seeds.clear();
    for (int s = 1; s <= rec.seeds; ++s) b.seeds.push_back(uint64_t(s));
  }
  held_out_report(m, t, o, b, name);
  return 0;
}

int calibrate_cmd(CalArgs a) {
  if (!a.check.empty()) return check_cmd(a);
  CalibrationTarget t;
  const bool explicit_targets = a.ucs != 0 || a.tensile != 0 || a.E != 0 || a.nu != -1;
  if (!a.rock.empty() && explicit_targets)
    throw ConfigError("--rock '" + a.rock +
                      "' sets all four targets from Table 2: give either --rock or --ucs-MPa, "
                      "--tensile-MPa, --E-GPa and --poisson, not both");
  if (!a.rock.empty()) {
    const std::string digits = a.rock.rfind("rock", 0) == 0 ? a.rock.substr(4) : a.rock;
    const int k = digits.size() == 1 && digits[0] >= '1' && digits[0] <= '5' ? digits[0] - '0' : 0;
    if (k == 0) throw ConfigError("--rock '" + a.rock + "': expected rock1 ... rock5 (Table 2)");
    const auto& row = paper::kTable2[k - 1];
    t = {row.ucs_MPa * 1e6, row.tensile_MPa * 1e6, row.E_GPa * 1e9, row.poisson};
    if (a.name.empty()) a.name = "rock" + std::to_string(k);
  } else {
    if (a.ucs <= 0 || a.tensile <= 0 || a.E <= 0 || a.nu < 0 || a.nu >= 0.5)
      throw ConfigError(
          "calibrate: give --rock rockN or all of --ucs-MPa, --tensile-MPa, --E-GPa, --poisson");
    t = {a.ucs * 1e6, a.tensile * 1e6, a.E * 1e9, a.nu};
    if (a.name.empty()) a.name = "custom";
  }
  CalibrationOptions opt = calibration_defaults();
  opt.name = a.name;
  opt.seeds = a.seeds;
  opt.verbose = !a.quiet;
  opt.friction = a.friction;
  opt.ratio_max = a.ratio_max;
  opt.bond = a.bond == "parallel" ? BondModel::kParallel : BondModel::kContact;
  opt.pb_lambda = a.pb_lambda;
  if (a.rmin_mm > 0) opt.ucs_spec.rmin = opt.brazilian_spec.rmin = a.rmin_mm * 1e-3;
  if (a.rmax_mm > 0) opt.ucs_spec.rmax = opt.brazilian_spec.rmax = a.rmax_mm * 1e-3;
  if (opt.ucs_spec.rmin > opt.ucs_spec.rmax)
    throw ConfigError("calibrate: --rmin-mm " + std::to_string(a.rmin_mm) +
                      " is larger than the largest radius");
  if (a.threads > 0) opt.threads = a.threads;
  opt.max_discs = a.max_discs;
  check_name(a.name);
  check_out_dir(a.out_dir);
  const CalibrationResult r = calibrate(t, opt);
  const CalibrationRecord rec = calibration_record(r, t, opt);
  save_material(a.out_dir + "/" + a.name + ".toml", r.material, r.spec, &rec);
  write_calibration_report(r, t, opt, a.out_dir + "/" + a.name + "-calibration.md");
  std::printf(
      "calibrate %s: UCS %.1f MPa (target %.1f), tensile %.2f (%.2f), E %.1f GPa (%.1f), "
      "nu %.3f (%.3f); %d lab runs, %.0f s; %s\n",
      a.name.c_str(), r.ucs.mean * 1e-6, t.ucs * 1e-6, r.tensile.mean * 1e-6, t.tensile * 1e-6,
      r.E.mean * 1e-9, t.E * 1e-9, r.nu.mean, t.nu, r.lab_runs, r.seconds,
      r.met ? "all targets met" : "NOT all targets met (see the report)");
  if (!a.held_out.empty()) held_out_report(r.material, t, opt, a, a.name);
  return 0;
}

const RegisterCommand reg("calibrate", [](CLI::App& app) -> std::function<int()> {
  auto a = std::make_shared<CalArgs>();
  app.description("calibrate micro parameters to a rock's UCS, tensile strength, E and nu");
  app.add_option("--rock", a->rock, "a Table 2 row: rock1 ... rock5");
  app.add_option("--ucs-MPa", a->ucs, "target uniaxial compressive strength [MPa]");
  app.add_option("--tensile-MPa", a->tensile, "target Brazilian tensile strength [MPa]");
  app.add_option("--E-GPa", a->E, "target Young's modulus [GPa]");
  app.add_option("--poisson", a->nu, "target Poisson's ratio");
  app.add_option("--name", a->name, "material name (default: the rock's)");
  app.add_option("--out-dir", a->out_dir, "where to write NAME.toml and NAME-calibration.md");
  CLI::Option* seeds = app.add_option(
      "--seeds", a->seeds,
      "the seeds fitted (default 1,...,8; --check: 1,...,N, N the file's calibration.seeds)");
  seeds->delimiter(',');
  app.add_option("--friction", a->friction, "particle friction coefficient (default 0.5, Table 1)")
      ->check(CLI::Range(0.0, 10.0));
  app.add_option("--ts-tn-max", a->ratio_max,
                 "upper bound on the bond shear/normal strength ratio (default 4)")
      ->check(CLI::Range(0.5, 100.0));
  app.add_option("--bond", a->bond, "bond model: contact (default) or parallel")
      ->check(CLI::IsMember({"contact", "parallel"}));
  app.add_option("--pb-lambda", a->pb_lambda, "parallel bond radius multiplier (default 1)")
      ->check(CLI::Range(0.05, 1.0));
  app.add_option("--rmin-mm", a->rmin_mm, "smallest disc radius of the packing (default 0.4)")
      ->check(CLI::Range(0.01, 100.0));
  app.add_option("--rmax-mm", a->rmax_mm, "largest disc radius of the packing (default 0.6)")
      ->check(CLI::Range(0.01, 100.0));
  app.add_option("--threads", a->threads, "lab runs side by side (default: all cores)")
      ->check(CLI::Range(1, 1024));
  app.add_option("--max-discs", a->max_discs,
                 "refuse specimens estimated above this many discs (default 1000000)")
      ->check(CLI::Range(1.0, 4e9));
  app.add_option("--held-out-seeds", a->held_out,
                 "also test the material on these seeds, none of --seeds, and write "
                 "NAME-heldout.md")
      ->delimiter(',');
  app.add_option("--check", a->check,
                 "no fit: test this material (a name or a .toml) on --held-out-seeds; "
                 "--seeds names the seeds it was fitted on");
  app.add_flag("--quiet", a->quiet, "no progress lines");
  return [a, seeds] {
    a->seeds_given = seeds->count() > 0;
    return calibrate_cmd(*a);
  };
});

}  // namespace
}  // namespace rockcut::tools
