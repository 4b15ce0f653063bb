// rockcut: the keys of the general scene "discs" (docs/user/discs-scene.md).
#include "drivers/discs_model.hpp"

namespace rockcut {
namespace {

constexpr double kBig = 1e9;

KeySpec required(const char* key, KeyType t, const char* unit, const char* doc, double lo = -kBig,
                 double hi = kBig) {
  KeySpec k{key, t, "", unit, doc, lo, hi};
  k.required = true;
  return k;
}

KeySpec table_list(const char* key, const char* doc, Schema fields) {
  KeySpec k{key, KeyType::kTableList, "[]", "", doc};
  k.fields = std::move(fields);
  return k;
}

Schema material_fields() {
  return {
      required("name", KeyType::kString, "", "material name, as discs name it"),
      {"file", KeyType::kString, "", "",
       "start from this material file (a name in materials/ or a path); fields given here "
       "override it"},
      {"density_kg_m3", KeyType::kFloat, "2700", "kg/m^3", "disc density", 1e-3, 1e6},
      {"kn_N_per_m", KeyType::kFloat, "1e9", "N/m",
       "particle normal stiffness (two in series make a contact's)", 1e-6, 1e18},
      {"ks_N_per_m", KeyType::kFloat, "4e8", "N/m", "particle shear stiffness", 0, 1e18},
      {"friction", KeyType::kFloat, "0.5", "", "friction coefficient (a contact takes the smaller)",
       0, 100},
      {"bond",
       KeyType::kString,
       "none",
       "",
       "bond model of bonds.mode",
       -1e308,
       1e308,
       {"none", "contact", "parallel"}},
      {"tn_strength", KeyType::kFloat, "0", "N or Pa",
       "mean bond tensile strength: a force (contact bond) or a stress (parallel bond)", 0, 1e30},
      {"ts_strength", KeyType::kFloat, "0", "N or Pa", "mean bond shear strength, as tn_strength",
       0, 1e30},
      {"strength_cov", KeyType::kFloat, "0", "",
       "bond strength deviation / mean (truncated normal, seeded by seed)", 0, 10},
      {"pb_lambda", KeyType::kFloat, "1", "", "parallel bond radius multiplier", 0.01, 10},
      {"pb_kn_Pa_per_m", KeyType::kFloat, "0", "Pa/m", "parallel bond normal stiffness per area", 0,
       1e30},
      {"pb_ks_Pa_per_m", KeyType::kFloat, "0", "Pa/m", "parallel bond shear stiffness per area", 0,
       1e30},
  };
}

Schema disc_fields() {
  return {
      {"id", KeyType::kInt, "0", "", "disc id (outputs name discs by it); 0 takes the row number",
       0, 4294967295.0},
      required("x_mm", KeyType::kFloat, "mm", "centre x"),
      required("y_mm", KeyType::kFloat, "mm", "centre y"),
      required("r_mm", KeyType::kFloat, "mm", "radius", 1e-9, kBig),
      {"vx_m_s", KeyType::kFloat, "0", "m/s", "initial velocity x", -1e6, 1e6},
      {"vy_m_s", KeyType::kFloat, "0", "m/s", "initial velocity y", -1e6, 1e6},
      {"spin_rad_s", KeyType::kFloat, "0", "rad/s", "initial angular velocity (counter-clockwise)",
       -1e9, 1e9},
      {"material", KeyType::kString, "", "", "material name; empty for the first [[material]]"},
      {"fix", KeyType::kString, "none", "",
       "fixed degrees of freedom (x, y, r, e.g. \"xy\", or all): they keep their initial "
       "velocity"},
  };
}

Schema wall_fields() {
  return {
      {"shape",
       KeyType::kString,
       "segment",
       "",
       "wall shape",
       -1e308,
       1e308,
       {"segment", "polyline", "arc"}},
      {"points_mm", KeyType::kFloatList, "[]", "mm",
       "segment: [x0, y0, x1, y1]; polyline: [x0, y0, x1, y1, x2, y2, ...]", -kBig, kBig},
      {"closed", KeyType::kBool, "false", "", "polyline: join the last point to the first"},
      {"centre_mm", KeyType::kFloatList, "[0, 0]", "mm", "arc: centre (x, y)", -kBig, kBig},
      {"radius_mm", KeyType::kFloat, "0", "mm", "arc: radius", 0, kBig},
      {"from_deg", KeyType::kFloat, "0", "deg", "arc: start angle (counter-clockwise from +x)",
       -720, 720},
      {"to_deg", KeyType::kFloat, "360", "deg",
       "arc: end angle (more than from_deg, by 360 at most)", -720, 1080},
      {"velocity_m_s", KeyType::kFloatList, "[0, 0]", "m/s", "translation velocity (vx, vy)", -1e6,
       1e6},
      {"spin_rad_s", KeyType::kFloat, "0", "rad/s", "rotation rate about the pivot", -1e9, 1e9},
      {"move_until_s", KeyType::kFloat, "0", "s",
       "the wall stops (velocity and spin to 0) at the first step at or past this time; 0 for "
       "never",
       0, 1e9},
      {"pivot_mm", KeyType::kFloatList, "[]", "mm",
       "centre of the rotation and of the group's moment; [] takes the arc's centre or the first "
       "point",
       -kBig, kBig},
      {"friction", KeyType::kFloat, "0", "", "wall friction (a contact takes the smaller)", 0, 100},
      {"kn_N_per_m", KeyType::kFloat, "0", "N/m",
       "wall normal stiffness, in series with the disc's; 0 takes the first material's kn", 0,
       1e18},
      {"ks_N_per_m", KeyType::kFloat, "0", "N/m", "wall shear stiffness; 0 takes the wall's kn", 0,
       1e18},
      {"group", KeyType::kString, "", "",
       "group name: walls.csv sums the force on each group; empty for wallN (N the row)"},
  };
}

}  // namespace

Schema discs_schema() {
  return {
      table_list("material", "materials ([[material]] rows; at least one)", material_fields()),
      table_list("disc", "discs listed one by one ([[disc]] rows)", disc_fields()),
      table_list("wall", "rigid walls ([[wall]] rows)", wall_fields()),
      {"discs.file", KeyType::kString, "", "",
       "more discs: a CSV file (columns id, x_m or x_mm, y_m or y_mm, r_m or r_mm, vx_m_s, "
       "vy_m_s, spin_rad_s, material, fix) or a results.h5 (a frame's state)"},
      {"discs.frame", KeyType::kInt, "-1", "",
       "frame of a results.h5 discs.file (from 0; -1 the last)", -1e9, 1e9},
      {"lattice.kind",
       KeyType::kString,
       "none",
       "",
       "more discs on a lattice",
       -1e308,
       1e308,
       {"none", "hex", "square"}},
      {"lattice.nx", KeyType::kInt, "10", "", "discs per row", 1, 1e7},
      {"lattice.ny", KeyType::kInt, "10", "", "rows", 1, 1e7},
      {"lattice.r_mm", KeyType::kFloat, "0.5", "mm", "disc radius", 1e-9, kBig},
      {"lattice.spacing_mm", KeyType::kFloat, "0", "mm",
       "centre distance of neighbours; 0 for touching discs (2 r)", 0, kBig},
      {"lattice.origin_mm", KeyType::kFloatList, "[0, 0]", "mm", "centre of the first disc", -kBig,
       kBig},
      {"lattice.jitter", KeyType::kFloat, "0", "",
       "random shift of each centre, up to this fraction of the spacing in x and y (seeded)", 0,
       0.5},
      {"lattice.velocity_m_s", KeyType::kFloatList, "[0, 0]", "m/s",
       "initial velocity of every "
       "lattice disc",
       -1e6, 1e6},
      {"lattice.random_speed_m_s", KeyType::kFloat, "0", "m/s",
       "add this speed to every lattice disc, each in a random direction (seeded)", 0, 1e6},
      {"lattice.material", KeyType::kString, "", "", "material name; empty for the first"},
      {"lattice.fix", KeyType::kString, "none", "",
       "fixed degrees of freedom of every lattice disc (x, y, r or all), as a disc's fix"},
      {"packing.kind",
       KeyType::kString,
       "none",
       "",
       "more discs packed PFC-style in a rectangle (the specimen generator of the lab tests)",
       -1e308,
       1e308,
       {"none", "rectangle"}},
      {"packing.width_mm", KeyType::kFloat, "20", "mm", "rectangle width", 1e-6, kBig},
      {"packing.height_mm", KeyType::kFloat, "20", "mm", "rectangle height", 1e-6, kBig},
      {"packing.origin_mm", KeyType::kFloatList, "[0, 0]", "mm", "lower-left corner", -kBig, kBig},
      {"packing.rmin_mm", KeyType::kFloat, "0.4", "mm", "smallest radius", 1e-9, kBig},
      {"packing.rmax_mm", KeyType::kFloat, "0.6", "mm", "largest radius", 1e-9, kBig},
      {"packing.porosity", KeyType::kFloat, "0.16", "", "target 2D porosity", 0.01, 0.49},
      {"packing.material", KeyType::kString, "", "", "material name; empty for the first"},
      {"bonds.mode",
       KeyType::kString,
       "none",
       "",
       "none; touching: every pair of one bonded material closer than bonds.gap_mm; file: the "
       "pairs of bonds.file",
       -1e308,
       1e308,
       {"none", "touching", "file"}},
      {"bonds.gap_mm", KeyType::kFloat, "0", "mm",
       "touching: largest gap bonded; 0 takes 1e-4 of the mean radius", 0, kBig},
      {"bonds.file", KeyType::kString, "", "",
       "file: a CSV (columns id_a, id_b, optional tn, ts) or a results.h5 (bonds intact at "
       "discs.frame)"},
      {"run.steps", KeyType::kInt, "0", "steps", "run this many steps (or give run.time_s)", 0,
       1e12},
      {"run.time_s", KeyType::kFloat, "0", "s", "run this simulated time (or give run.steps)", 0,
       1e9},
      {"output.trajectory_ids", KeyType::kFloatList, "[]", "",
       "ids of the discs written to trajectory.csv", 0, 4294967295.0},
      {"output.trajectory_every", KeyType::kInt, "1", "steps", "steps between trajectory rows", 1,
       1e9},
      {"output.walls_every", KeyType::kInt, "0", "steps",
       "steps between walls.csv rows (force on every wall group); 0 takes output.history_every", 0,
       1e9},
      {"output.state_every", KeyType::kInt, "0", "steps",
       "steps between states in results.h5 (beside the first and the last); 0 for none", 0, 1e12},
      {"output.state_at_steps", KeyType::kFloatList, "[]", "steps",
       "more steps at which results.h5 takes the state", 0, 1e12},
      {"output.results_h5", KeyType::kBool, "true", "",
       "write results.h5 (H5MD): the first, the last and the chosen states"},
  };
}

}  // namespace rockcut
