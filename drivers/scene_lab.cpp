// rockcut: the laboratory scenes "ucs" and "brazilian" (docs/dev/model.md, "Laboratory
// tests"): a calibrated material's specimen loaded by two platens; the curve and the
// macro properties in summary.json (ucs_MPa, E_GPa, poisson; tensile_MPa).
#include "drivers/scene_lab.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "drivers/labtests.hpp"
#include "drivers/scene.hpp"
#include "drivers/scene_specimen.hpp"
#include "setup/material_io.hpp"
#include "setup/specimen.hpp"

namespace rockcut {
namespace {

Schema lab_schema(bool ucs) {
  Schema s = {
      {"material", KeyType::kString, "rock5", "",
       "material name (materials/NAME.toml) or path to a material file"},
      {"specimen.rmin_mm", KeyType::kFloat, "0", "mm",
       "smallest disc radius; 0 takes the material's", 0, 100},
      {"specimen.rmax_mm", KeyType::kFloat, "0", "mm",
       "largest disc radius; 0 takes the material's", 0, 100},
      {"specimen.porosity", KeyType::kFloat, "0", "", "target 2D porosity; 0 takes the material's",
       0, 0.5},
      {"specimen.file", KeyType::kString, "", "",
       "specimen cache: loaded if it exists, else generated and saved there"},
      {"lab.platen_speed_m_s", KeyType::kFloat, "0.1", "m/s",
       "speed of each platen toward the other (halving it changes UCS by 1.4%, "
       "docs/findings/calibration.md)",
       1e-6, 100},
      {"lab.platen_friction", KeyType::kFloat, "0", "", "platen-rock friction coefficient", 0, 10},
      {"lab.stop_fraction", KeyType::kFloat, "0.7", "",
       "stop when the post-peak load falls below this fraction of the peak", 0.05, 0.99},
      {"lab.max_strain", KeyType::kFloat, "0.03", "",
       "hard stop on the axial strain (platen travel / size)", 1e-4, 0.5},
  };
  if (ucs) {
    s.push_back({"specimen.width_mm", KeyType::kFloat, "0", "mm",
                 "specimen width; 0 takes the material's calibration specimen (25 mm for the "
                 "shipped rocks)",
                 0, 1e4});
    s.push_back({"specimen.height_mm", KeyType::kFloat, "0", "mm",
                 "specimen height (loading direction); 0 takes the material's (50 mm)", 0, 1e4});
  } else {
    s.push_back({"specimen.diameter_mm", KeyType::kFloat, "0", "mm",
                 "disc diameter; 0 takes the material's (40 mm)", 0, 1e4});
  }
  return s;
}

struct LabSetup {
  Material mat;
  SpecimenSpec spec;
  CalibrationRecord record;
  LabOptions lab;
};

LabSetup lab_setup(const Config& cfg, bool ucs) {
  LabSetup ls;
  const std::string& name = cfg.str("material");
  const std::string path = std::filesystem::exists(name) ? name : find_material(name);
  ls.mat = load_material(path, &ls.spec, &ls.record);
  if (cfg.num("specimen.rmin_mm") > 0) ls.spec.rmin = cfg.num("specimen.rmin_mm") * 1e-3;
  if (cfg.num("specimen.rmax_mm") > 0) ls.spec.rmax = cfg.num("specimen.rmax_mm") * 1e-3;
  if (cfg.num("specimen.porosity") > 0) ls.spec.porosity = cfg.num("specimen.porosity");
  if (ls.spec.rmin > ls.spec.rmax) cfg.fail("specimen.rmin_mm", "larger than the largest radius");
  ls.spec.density = ls.mat.density;
  if (ucs) {
    ls.spec.shape = SpecimenShape::kRectangle;
    ls.spec.x0 = ls.spec.y0 = 0.0;
    if (cfg.num("specimen.width_mm") > 0) ls.spec.width = cfg.num("specimen.width_mm") * 1e-3;
    if (cfg.num("specimen.height_mm") > 0) ls.spec.height = cfg.num("specimen.height_mm") * 1e-3;
  } else {
    ls.spec.shape = SpecimenShape::kCircle;
    ls.spec.x0 = ls.spec.y0 = 0.0;
    if (cfg.num("specimen.diameter_mm") > 0)
      ls.spec.diameter = cfg.num("specimen.diameter_mm") * 1e-3;
  }
  ls.lab.platen_speed = cfg.num("lab.platen_speed_m_s");
  ls.lab.platen_mu = cfg.num("lab.platen_friction");
  ls.lab.stop_fraction = cfg.num("lab.stop_fraction");
  ls.lab.max_strain = cfg.num("lab.max_strain");
  ls.lab.threads = 0;  // the run's --threads decides
  apply_sim_keys(cfg, ls.lab.sim);
  ls.lab.record_every = int(cfg.integer("output.history_every"));
  return ls;
}

nlohmann::json lab_base(const Config& cfg, const LabSetup& ls, const Specimen& sp,
                        const LabRun& run, int tensile, int shear) {
  Model none;
  nlohmann::json j = base_summary(cfg, none, run.seconds, run.steps);
  j["discs"] = run.discs;
  j["bonds"] = {{"total", run.bonds}};
  j["walls"] = run.walls;
  j["time_s"] = run.time;
  j["timestep_s"] = run.dt;
  j["cracks"] = {{"tensile", tensile}, {"shear", shear}, {"total", tensile + shear}};
  j["particle_steps_per_s"] =
      run.seconds > 0 ? double(run.discs) * double(run.steps) / run.seconds : 0.0;
  j["material"] = ls.mat.name;
  const SpecimenReport& rep = sp.report;
  j["specimen"] = {{"discs", rep.discs},
                   {"porosity", rep.porosity},
                   {"coordination", rep.coordination},
                   {"residual_stress_MPa", rep.residual_stress * 1e-6},
                   {"rmin_mm", rep.rmin * 1e3},
                   {"rmax_mm", rep.rmax * 1e3},
                   {"generation_seconds", rep.seconds},
                   {"equilibrium", specimen_equilibrium_json(sp)}};
  if (ls.record.present)
    j["material_calibration"] = {{"ucs_MPa", ls.record.ucs_MPa},
                                 {"tensile_MPa", ls.record.tensile_MPa},
                                 {"E_GPa", ls.record.E_GPa},
                                 {"poisson", ls.record.poisson}};
  j["platen_speed_m_s"] = ls.lab.platen_speed;
  j["settle"] = {{"steps", ls.lab.settle_steps},
                 {"cracks", run.settle_cracks},
                 {"kinetic_J_at_end", run.settle_kinetic},
                 {"loose_discs_removed", run.loose_removed},
                 {"note",
                  "free cycles of the bonded specimen before the platens were placed touching "
                  "its top and bottom; velocities zeroed, its cracks dropped from the counts; "
                  "unbonded discs reaching past the bonded body (a platen would start inside "
                  "them) are left out and the rest settled again"}};
  j["platen_gap_at_start_mm"] = run.start_gap * 1e3;
  if (!run.energy.is_null()) j["energy"] = run.energy;
  return j;
}

nlohmann::json fit_json(const FitWindow& w) {
  return {{"window_of_peak", {w.lo, w.hi}},
          {"stress_MPa", {w.stress_lo * 1e-6, w.stress_hi * 1e-6}},
          {"axial_strain", {w.strain_lo, w.strain_hi}},
          {"points", w.points}};
}

// The bond-strength seed calibrate() uses for the same specimen seed, so that a lab
// scene of a material reproduces its calibration run for run.
uint64_t lab_bond_seed(const Config& cfg) { return static_cast<uint64_t>(cfg.integer("seed")); }

int run_ucs_scene(const Config& cfg, const RunOptions& opt) {
  const LabSetup ls = lab_setup(cfg, true);
  const Specimen sp = scene_specimen(cfg, "specimen.file", ls.spec, opt);
  const UcsResult r = run_ucs(sp, ls.mat, ls.lab, lab_bond_seed(cfg));
  write_ucs_csv(r, opt.out_dir + "/stress_strain.csv");
  nlohmann::json j = lab_base(cfg, ls, sp, r.run, r.tensile, r.shear);
  j["ucs_MPa"] = r.ucs * 1e-6;
  j["E_GPa"] = r.E * 1e-9;
  j["poisson"] = r.nu;
  j["E_fit"] = fit_json(r.E_fit);
  j["E_fit"]["note"] = "least-squares slope of axial stress on axial strain over the window";
  j["poisson_fit"] = fit_json(r.nu_fit);
  j["poisson_fit"]["note"] = "least-squares slope of lateral on axial strain over the window";
  j["crack_initiation_MPa"] = r.sigma_ci * 1e-6;
  j["strain_at_peak"] = r.strain_at_peak;
  j["stress_at_first_step_MPa"] = r.run.initial_load * 1e-6;
  if (opt.sink) {
    PlotRequest pr;
    pr.file = opt.out_dir + "/stress_strain.png";
    pr.title = "Uniaxial compression (" + ls.mat.name + ")";
    pr.xlabel = "strain [%]";
    pr.ylabel = "axial stress [MPa]";
    std::vector<double> ea, s;
    for (const UcsRow& row : r.curve) {
      ea.push_back(row.strain_axial * 100);
      s.push_back(row.stress * 1e-6);
    }
    pr.x = ea;
    pr.series = {{"axial", s}};
    opt.sink->plot(pr);
    j["images"] = opt.sink->finish();
  }
  write_json(opt.out_dir, "summary.json", j);
  if (!opt.quiet)
    std::printf("ucs: %zu discs: UCS %.1f MPa, E %.1f GPa, nu %.3f (%.1f s)\n", r.run.discs,
                r.ucs * 1e-6, r.E * 1e-9, r.nu, r.run.seconds);
  return 0;
}

int run_brazilian_scene(const Config& cfg, const RunOptions& opt) {
  const LabSetup ls = lab_setup(cfg, false);
  const Specimen sp = scene_specimen(cfg, "specimen.file", ls.spec, opt);
  const BrazilianResult r = run_brazilian(sp, ls.mat, ls.lab, lab_bond_seed(cfg));
  write_brazilian_csv(r, opt.out_dir + "/force_displacement.csv");
  nlohmann::json j = lab_base(cfg, ls, sp, r.run, r.tensile, r.shear);
  j["tensile_MPa"] = r.sigma_t * 1e-6;
  j["peak_force_N"] = r.f_max;
  j["force_at_first_step_N"] = r.run.initial_load;
  if (opt.sink) {
    PlotRequest pr;
    pr.file = opt.out_dir + "/force_displacement.png";
    pr.title = "Brazilian test (" + ls.mat.name + ")";
    pr.xlabel = "platen approach [mm]";
    pr.ylabel = "force [kN per m of thickness]";
    std::vector<double> d, f;
    for (const BrazilianRow& row : r.curve) {
      d.push_back(row.displacement * 1e3);
      f.push_back(row.force * 1e-3);
    }
    pr.x = d;
    pr.series = {{"platen force", f}};
    opt.sink->plot(pr);
    j["images"] = opt.sink->finish();
  }
  write_json(opt.out_dir, "summary.json", j);
  if (!opt.quiet)
    std::printf("brazilian: %zu discs: tensile strength %.2f MPa (%.1f s)\n", r.run.discs,
                r.sigma_t * 1e-6, r.run.seconds);
  return 0;
}

}  // namespace

void register_lab_scenes() {
  // A lab test runs in seconds and writes no checkpoint: those keys would do nothing.
  const std::vector<std::string> unused = {"output.checkpoint_every", "output.checkpoint_every_s"};
  register_scene_type({"ucs", "uniaxial compression of a rectangular specimen", lab_schema(true),
                       run_ucs_scene, unused});
  register_scene_type({"brazilian", "Brazilian test of a disc specimen", lab_schema(false),
                       run_brazilian_scene, unused});
}

}  // namespace rockcut
