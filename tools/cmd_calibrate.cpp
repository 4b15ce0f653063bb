// rockcut calibrate (--rock rockN | --ucs-MPa U --tensile-MPa T --E-GPa E --poisson NU)
//                   [--name NAME] [--out-dir DIR] [--seeds 1,2,3] [--friction MU]
//                   [--ts-tn-max B] [--bond contact|parallel] [--pb-lambda L]
//                   [--rmin-mm R --rmax-mm R] [--threads N] [--max-discs N]
// Finds the micro parameters that reproduce a target with a bounded number of lab
// runs; writes DIR/NAME.toml (loadable by scenes as material = "NAME") and
// DIR/NAME-calibration.md. The arguments (NAME a plain file name, DIR a folder it can
// write, --rock or the four targets, the specimens' size) are checked before any run.
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>

#include "drivers/calibrate.hpp"
#include "io/config.hpp"
#include "setup/material_io.hpp"
#include "studies/paper_reference.hpp"
#include "tools/commands.hpp"

namespace rockcut::tools {
namespace {

struct CalArgs {
  std::string rock, name, out_dir = "materials";
  double ucs = 0, tensile = 0, E = 0, nu = -1;
  std::vector<uint64_t> seeds = {1, 2, 3};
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

int calibrate_cmd(CalArgs a) {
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
  app.add_option("--seeds", a->seeds, "verification seeds")->delimiter(',');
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
  app.add_flag("--quiet", a->quiet, "no progress lines");
  return [a] { return calibrate_cmd(*a); };
});

}  // namespace
}  // namespace rockcut::tools
