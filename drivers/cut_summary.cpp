// rockcut: the summary of a finished cut: the paper's results and their definitions
// (docs/dev/model.md), beside the paper's own numbers.
#include "drivers/cut_summary.hpp"

#include <algorithm>
#include <cmath>

#include "analysis/analytical.hpp"
#include "analysis/cut_analysis.hpp"
#include "analysis/cut_stages.hpp"
#include "analysis/force_peaks.hpp"
#include "analysis/fragments.hpp"
#include "drivers/cut_scene.hpp"
#include "io/checkpoint.hpp"

namespace rockcut {

std::vector<std::string> cut_history_names() {
  return {"penetration_mm", "travel_mm", "time_s",    "Fc_N",  "Fn_N",
          "tensile",        "shear",     "kinetic_J", "work_J"};
}

namespace {

nlohmann::json analytical_estimates(const CutSetup& s) {
  if (!s.record.present || s.record.ucs_MPa <= 0 || s.record.tensile_MPa <= 0)
    return {{"note", "the material file has no calibrated UCS and tensile strength"}};
  CuttingCase c;
  c.ucs = s.record.ucs_MPa * 1e6;
  c.sigma_t = s.record.tensile_MPa * 1e6;
  c.cut_depth = s.pick.cut_depth;
  c.cone_angle = s.pick.cone_angle;
  c.rake = M_PI / 2 - s.pick.attack_angle - s.pick.cone_angle / 2;
  c.tool_friction = s.pick.mu;
  c.width = s.pick.shank_diameter;
  const ForceEstimates f = cutting_force_estimates(c);
  return {{"evans_N", f.evans},
          {"goktan_N", f.goktan},
          {"nishimatsu_N", f.nishimatsu},
          {"evans_N_per_m", f.evans_per_m},
          {"goktan_N_per_m", f.goktan_per_m},
          {"nishimatsu_N_per_m", f.nishimatsu_per_m},
          {"width_assumed_m", c.width},
          {"note",
           "3D estimates for a conical pick [N]; the *_per_m values divide by the width "
           "assumed (the shank diameter), to compare with the 2D force per metre of thickness"}};
}

// The stage samples of the fragment checks: each chip_hist row ends with stage_row
// less its penetration, which is the row's first entry.
std::vector<std::vector<double>> stage_rows(const nlohmann::json& st) {
  std::vector<std::vector<double>> out;
  const size_t n = stage_row_names().size() - 1;
  for (const auto& row : st.value("chip_hist", std::vector<std::vector<double>>{})) {
    if (row.size() < n + 1 || !std::isfinite(row.back())) continue;  // no sample (old checkpoint)
    std::vector<double> r = {row[0]};
    r.insert(r.end(), row.end() - static_cast<std::ptrdiff_t>(n), row.end());
    out.push_back(r);
  }
  return out;
}

}  // namespace

nlohmann::json cut_summary(const Config& cfg, const CutSetup& s, Model& m, const nlohmann::json& st,
                           double wall_s) {
  nlohmann::json j = base_summary(cfg, m, wall_s, st.at("steps").get<int64_t>());
  const auto hist = st.at("hist").get<std::vector<std::vector<double>>>();
  ForceHistory fh;
  double peak = 0, peak_pen = 0;
  for (const auto& row : hist) {
    fh.penetration.push_back(row[0] * 1e-3);
    fh.fc.push_back(row[3]);
    if (row[3] > peak) peak = row[3], peak_pen = row[0];
  }
  const int fixed = m.walls.group("fixed");
  const auto boundary = discs_touching_walls(m.p, m.walls, {fixed}, 0.05 * s.spec.rmin);
  const auto initial = bonds_per_disc(m.bonds, m.p.size(), false);
  const FragmentResult fr = find_fragments(m.p, m.bonds, boundary, initial);
  CutAnalysisParams cp;
  cp.porosity = s.spec.porosity;
  cp.cut_depth = s.pick.cut_depth;
  cp.thickness = m.params.sim.thickness;
  cp.work = st.at("work").get<double>();  // the per-step sum, as history.csv's work_J
  const double travel = s.speed * m.time;
  const CutAnalysis a = analyse_cut(m.p, m.bonds, m.cracks, fr, initial,
                                    pick_tip_point(s.pick, travel), fh, cp, &boundary);
  nlohmann::json aj = to_json(a);
  for (auto it = aj.begin(); it != aj.end(); ++it)
    if (it.key() != "cracks") j[it.key()] = it.value();
  const auto left = st.value("left_body_at", std::vector<double>{});
  if (left.size() == m.p.size()) {  // fragment checks were on
    for (size_t k = 0; k < a.fragments.size(); ++k)
      j["fragments"][k]["detached_at_mm"] = left[a.fragments[k].first_disc];
    j["main_chip_detached_at_mm"] =
        a.fragments.empty() ? nlohmann::json() : nlohmann::json(left[a.fragments[0].first_disc]);
  }
  if (s.fragments_every > 0)
    j["stages"] = stages_summary(stage_rows(st), m.cracks, fh, pick_tip_point(s.pick, travel),
                                 cut_penetration(s, travel));
  j["peak_cutting_force_N"] = peak;
  j["peak_penetration_mm"] = peak_pen;
  j["peak_cutting_force_per_step_N"] = st.value("peak_fc", 0.0);
  j["peak_per_step_penetration_mm"] = st.value("peak_fc_pen", 0.0) * 1e3;
  j["peak_definitions"] = {
      {"peak_cutting_force_N",
       "the largest mean of F_c over one history interval (output.history_every_mm of "
       "penetration): the force curve of history.csv and force.png"},
      {"peak_cutting_force_per_step_N", "the largest F_c of any single step"}};
  j["mean_cutting_force_N"] = a.mean_force;
  // The linear cutting test's observables; they mean most over a cut of several chips.
  j["long_cut"] =
      to_json(long_cut_result(fh.penetration, fh.fc, a.mean_force, a.fragments, s.pick.cut_depth));
  j["penetration_mm"] = cut_penetration(s, travel) * 1e3;
  j["travel_mm"] = travel * 1e3;
  j["thickness_m"] = m.params.sim.thickness;
  j["force_unit"] = "N per thickness_m of disc thickness (2D)";
  j["material"] = {{"name", s.mat.name},          {"file", s.material_path},
                   {"ucs_MPa", s.record.ucs_MPa}, {"tensile_MPa", s.record.tensile_MPa},
                   {"E_GPa", s.record.E_GPa},     {"poisson", s.record.poisson},
                   {"kn_N_per_m", s.mat.kn}};
  if (s.mat.bond == BondModel::kContact && s.mat.kn > 0 && s.mat.tn_mean > 0) {
    // The dimensionless groups of a contact-bonded rock: rocks equal in them cut alike
    // (forces scaled by kn) at quasi-static speed (tests/system/test_cut_similarity.cpp).
    j["material"]["tn_over_kn_um"] = s.mat.tn_mean / s.mat.kn * 1e6;
    j["material"]["ts_over_tn"] = s.mat.ts_mean / s.mat.tn_mean;
    j["material"]["kn_over_ks"] = s.mat.kn / s.mat.ks;
    j["material"]["friction"] = s.mat.mu;
  }
  j["pick"] = {{"corner_radius_mm", s.pick.corner_radius * 1e3},
               {"cone_angle_deg", s.pick.cone_angle * 180 / M_PI},
               {"attack_angle_deg", s.pick.attack_angle * 180 / M_PI},
               {"cut_depth_mm", s.pick.cut_depth * 1e3},
               {"speed_m_s", s.speed}};
  j["analytical"] = analytical_estimates(s);
  if (j["analytical"].contains("evans_N_per_m"))
    j["analytical"]["peak_over_evans_per_m"] =
        peak / j["analytical"]["evans_N_per_m"].get<double>();
  j["paper"] = {{"main_chip_length_mm_simulation", 33}, {"main_chip_length_mm_experiment", 38}};
  j["main_chip_definitions"] = {
      {"main_chip_length_mm", "detached: clusters of intact bonds (docs/dev/model.md)"},
      {"outlined_chip_length_mm",
       "outlined by the crack network, gaps under the link distance closed "
       "(docs/dev/model.md); the paper read its chip off the crack map"}};
  j["quasi_static_speed_limit_m_s"] = kQuasiStaticSpeed;
  j["state_hash"] = model_hash(m);  // bit identity of a resumed run (io engineer)
  j["settle"] = {{"steps", s.settle_steps},
                 {"cracks", st.at("settle_cracks")},
                 {"loose_discs", st.at("settle_loose")},
                 {"thrown_discs", st.at("settle_thrown")},
                 {"kinetic_J_at_end", st.at("settle_kinetic")},
                 {"note",
                  "free cycles of the bonded block before the supports were placed, then "
                  "velocities zeroed; the bonds it broke are dropped and not in the crack "
                  "log; loose discs are those it left with no bond and carry most of the "
                  "kinetic energy left at its end; thrown discs are those it threw outside "
                  "the bonded block's extents, removed before the supports were placed"}};
  j["specimen"] = {{"discs", m.p.size()},
                   {"rmin_mm", s.spec.rmin * 1e3},
                   {"rmax_mm", s.spec.rmax * 1e3},
                   {"porosity", s.spec.porosity}};
  return j;
}

}  // namespace rockcut
