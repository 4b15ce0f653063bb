// rockcut: the pick-cutting scene: keys, the block and the pick.
#include "drivers/cut_scene.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "analysis/fragments.hpp"
#include "drivers/scene_specimen.hpp"
#include "engine/engine.hpp"
#include "engine/fields.hpp"
#include "engine/order.hpp"
#include "setup/bonds.hpp"

namespace rockcut {

Schema cut_schema() {
  return {
      {"material", KeyType::kString, "rock5", "",
       "material name (materials/NAME.toml) or path to a material file"},
      {"block.width_mm", KeyType::kFloat, "90", "mm", "rock block width along the cut", 5, 2000},
      {"block.height_mm", KeyType::kFloat, "52.5", "mm",
       "rock block height (must exceed the cut depth)", 2, 2000},
      {"block.rmin_mm", KeyType::kFloat, "0", "mm", "smallest disc radius; 0 takes the material's",
       0, 100},
      {"block.rmax_mm", KeyType::kFloat, "0", "mm", "largest disc radius; 0 takes the material's",
       0, 100},
      {"block.porosity", KeyType::kFloat, "0", "", "target 2D porosity; 0 takes the material's", 0,
       0.5},
      {"block.specimen_file", KeyType::kString, "", "",
       "specimen cache: loaded if it exists, else generated and saved there"},
      {"block.carve_from_width_mm", KeyType::kFloat, "0", "mm",
       "pack a wider block and carve this one out of it at the entry face; 0 for off", 0, 4000},
      {"block.carve_from_height_mm", KeyType::kFloat, "0", "mm",
       "pack a deeper block and carve this one out of it at the top; 0 for off", 0, 4000},
      {"pick.cone_angle_deg", KeyType::kFloat, "75", "deg",
       "included angle of the conical tip, theta", 10, 170},
      {"pick.attack_angle_deg", KeyType::kFloat, "40", "deg",
       "pick axis against the cutting direction, phi", 5, 85},
      {"pick.corner_radius_mm", KeyType::kFloat, "2", "mm", "tip corner radius; 0 for a sharp apex",
       0, 10},
      {"pick.shank_diameter_mm", KeyType::kFloat, "20", "mm", "shank diameter d", 1, 200},
      {"pick.cut_depth_mm", KeyType::kFloat, "15", "mm",
       "cutting thickness h: the tip's depth below the top", 0.5, 500},
      {"pick.speed_m_s", KeyType::kFloat, "0.5", "m/s",
       "pick speed along the cut (the paper: 1 m/min = 0.0167 m/s)", 1e-5, 100},
      {"pick.friction", KeyType::kFloat, "0.5", "", "pick-rock friction coefficient", 0, 10},
      {"pick.kn_N_per_m", KeyType::kFloat, "0", "N/m",
       "pick wall stiffness; 0 takes the material's particle kn", 0, 1e16},
      {"pick.start_gap_mm", KeyType::kFloat, "0.05", "mm",
       "gap between the pick and the block at the start", 0, 100},
      {"cut.stop_penetration_mm", KeyType::kFloat, "2", "mm", "stop at this penetration", 0.01,
       1000},
      {"cut.stop_travel_mm", KeyType::kFloat, "0", "mm",
       "stop after this pick travel instead; 0 for off", 0, 10000},
      {"cut.settle_steps", KeyType::kInt, "2000", "",
       "cycles of the bonded block free of walls before the supports are placed; 0 keeps the "
       "generation walls' positions",
       0, 10000000},
      {"output.maps_at_mm", KeyType::kFloatList, "[0.5, 1.0, 1.5, 2.0]", "mm",
       "penetrations of the crack-map images (and HDF5 frames)", 0, 1e4},
      {"output.movie_every_mm", KeyType::kFloat, "0.02", "mm",
       "penetration between movie frames; 0 for no movie", 0, 100},
      {"output.history_every_mm", KeyType::kFloat, "0.01", "mm",
       "penetration between force-history rows", 1e-4, 100},
      {"output.fragments_every_mm", KeyType::kFloat, "0.05", "mm",
       "penetration between fragment checks (when each chip came off, chip_history.csv); 0 for "
       "none",
       0, 100},
      {"output.window_mm", KeyType::kFloat, "45", "mm",
       "side of the image window around the tip; 0 for the whole block", 0, 1e4},
      {"output.image_width_px", KeyType::kInt, "1600", "px", "crack-map width", 64, 8192},
      {"output.image_height_px", KeyType::kInt, "1000", "px", "crack-map height", 64, 8192},
      {"output.colour_mode",
       KeyType::kString,
       "plain",
       "",
       "disc colours of the crack maps",
       -1e308,
       1e308,
       {"plain", "fragment", "broken_bonds", "displacement", "speed"}},
      {"output.results_h5", KeyType::kBool, "true", "",
       "write results.h5 (H5MD) with frames at output.maps_at_mm"},
  };
}

CutSetup cut_setup(const Config& cfg) {
  CutSetup s;
  const std::string& name = cfg.str("material");
  s.material_path = std::filesystem::exists(name) ? name : find_material(name);
  s.mat = load_material(s.material_path, &s.spec, &s.record);
  const double W = cfg.num("block.width_mm") * 1e-3, H = cfg.num("block.height_mm") * 1e-3;
  if (cfg.num("block.rmin_mm") > 0) s.spec.rmin = cfg.num("block.rmin_mm") * 1e-3;
  if (cfg.num("block.rmax_mm") > 0) s.spec.rmax = cfg.num("block.rmax_mm") * 1e-3;
  if (cfg.num("block.porosity") > 0) s.spec.porosity = cfg.num("block.porosity");
  if (s.spec.rmin > s.spec.rmax) cfg.fail("block.rmin_mm", "larger than the largest radius");
  // A carved block shares its discs and bond strengths near the pick with the block it
  // is carved from: the block-size check then compares boundaries, not packings.
  const double Wc = cfg.num("block.carve_from_width_mm") * 1e-3;
  const double Hc = cfg.num("block.carve_from_height_mm") * 1e-3;
  if (Wc > 0 && Wc < W) cfg.fail("block.carve_from_width_mm", "less than block.width_mm");
  if (Hc > 0 && Hc < H) cfg.fail("block.carve_from_height_mm", "less than block.height_mm");
  s.block_width = W;
  s.block_height = H;
  s.spec.shape = SpecimenShape::kRectangle;
  s.spec.width = Wc > 0 ? Wc : W;
  s.spec.height = Hc > 0 ? Hc : H;
  s.spec.x0 = 0.0;
  s.spec.y0 = -s.spec.height;
  s.spec.density = s.mat.density;
  PickParams& p = s.pick;
  p.cone_angle = cfg.num("pick.cone_angle_deg") * M_PI / 180.0;
  p.attack_angle = cfg.num("pick.attack_angle_deg") * M_PI / 180.0;
  p.corner_radius = cfg.num("pick.corner_radius_mm") * 1e-3;
  p.shank_diameter = cfg.num("pick.shank_diameter_mm") * 1e-3;
  p.cut_depth = cfg.num("pick.cut_depth_mm") * 1e-3;
  if (p.cut_depth >= H) cfg.fail("pick.cut_depth_mm", "not less than block.height_mm");
  p.mu = cfg.num("pick.friction");
  p.kn = p.ks = cfg.num("pick.kn_N_per_m") > 0 ? cfg.num("pick.kn_N_per_m") : s.mat.kn;
  try {
    (void)pick_geometry(p);
  } catch (const std::exception& e) {
    cfg.fail("pick.corner_radius_mm", e.what());
  }
  // Place the leading point start_gap ahead of the entry face x = 0.
  s.x_entry = 0.0;
  p.tip_x = 0.0;
  p.tip_x = s.x_entry - cfg.num("pick.start_gap_mm") * 1e-3 - pick_leading_x(p);
  s.speed = cfg.num("pick.speed_m_s");
  s.stop_penetration = cfg.num("cut.stop_penetration_mm") * 1e-3;
  s.stop_travel = cfg.num("cut.stop_travel_mm") * 1e-3;
  s.settle_steps = cfg.integer("cut.settle_steps");
  for (double v : cfg.list("output.maps_at_mm")) s.maps_at.push_back(v * 1e-3);
  s.movie_every = cfg.num("output.movie_every_mm") * 1e-3;
  s.history_every = cfg.num("output.history_every_mm") * 1e-3;
  s.fragments_every = cfg.num("output.fragments_every_mm") * 1e-3;
  s.window_size = cfg.num("output.window_mm") * 1e-3;
  if (s.speed > kQuasiStaticSpeed)
    std::fprintf(
        stderr,
        "rockcut: warning: %s: pick.speed_m_s = %g is above %g m/s, the fastest speed whose "
        "peak force and crack count agree with the paper's 1 m/min within their 8-seed "
        "intervals; the mean force is speed-dependent from 0.25 m/s "
        "(docs/findings/accuracy.md)\n",
        cfg.file.c_str(), s.speed, kQuasiStaticSpeed);
  return s;
}

double cut_penetration(const CutSetup& s, double travel) {
  return pick_penetration(s.pick, s.x_entry, travel);
}

namespace {

Wall fixed_segment(double ax, double ay, double bx, double by, const Material& mat, int group) {
  Wall w;
  w.ax = ax;
  w.ay = ay;
  w.bx = bx;
  w.by = by;
  w.kn = w.ks = mat.kn;
  w.mu = mat.mu;
  w.group = group;
  return w;
}

// Removes the discs not flagged in keep, with their bonds and contacts; the others keep
// their bonds, strengths and contact forces, renumbered in order (so the pairs stay
// sorted by key). The pair list is rebuilt before the next step.
void remove_discs(Model& m, const std::vector<char>& keep) {
  const size_t n = m.p.size();
  std::vector<uint32_t> to(n, UINT32_MAX);
  uint32_t next = 0;
  for (size_t k = 0; k < n; ++k)
    if (keep[k]) to[k] = next++;
  if (next == n) return;
  m.p.compact(keep);
  BondState& b = m.bonds;
  std::vector<char> keep_bond(b.size());
  std::vector<int32_t> bond_to(b.size(), -1);
  int32_t kept = 0;
  for (size_t q = 0; q < b.size(); ++q)
    if ((keep_bond[q] = keep[b.i[q]] && keep[b.j[q]])) bond_to[q] = kept++;
  fields::compact(b, keep_bond);
  for (size_t q = 0; q < b.size(); ++q) b.i[q] = to[b.i[q]], b.j[q] = to[b.j[q]];
  ContactList& c = m.contacts;
  std::vector<char> keep_pair(c.size());
  size_t bonded = 0;
  for (size_t k = 0; k < c.size(); ++k) {
    keep_pair[k] = keep[c.i[k]] && keep[c.j[k]];
    bonded += k < c.bonded && keep_pair[k];
  }
  fields::compact(c, keep_pair);
  c.bonded = bonded;
  for (size_t k = 0; k < c.size(); ++k) {
    c.i[k] = to[c.i[k]];
    c.j[k] = to[c.j[k]];
    c.bond[k] = c.bond[k] < 0 ? -1 : bond_to[c.bond[k]];
  }
  m.need_rebuild = true;
}

// Keeps the discs lying wholly inside x <= xmax, y >= ymin.
void carve(Model& m, double xmax, double ymin) {
  std::vector<char> keep(m.p.size());
  for (size_t k = 0; k < keep.size(); ++k)
    keep[k] = m.p.x[k] + m.p.r[k] <= xmax && m.p.y[k] - m.p.r[k] >= ymin;
  remove_discs(m, keep);
}

// A disc (or small cluster) the settling frees can leave the block at metres per second
// (the locked-in stress it held); the supports placed at the block's extents would then
// stand off the rock by that flight (1.8 mm behind the default block at seed 3, which the
// pick then pushed as a whole). Removes what lies outside the extents of the largest
// bonded cluster, the rock; returns how many discs.
int drop_thrown_discs(Model& m) {
  const size_t n = m.p.size();
  const FragmentResult fr =
      find_fragments(m.p, m.bonds, std::vector<uint8_t>(n, 0), bonds_per_disc(m.bonds, n, false));
  if (fr.fragments.empty()) return 0;
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  for (size_t k = 0; k < n; ++k) {
    if (fr.id[k] != 1) continue;
    x0 = std::min(x0, m.p.x[k] - m.p.r[k]);
    x1 = std::max(x1, m.p.x[k] + m.p.r[k]);
    y0 = std::min(y0, m.p.y[k] - m.p.r[k]);
    y1 = std::max(y1, m.p.y[k] + m.p.r[k]);
  }
  std::vector<char> keep(n);
  int thrown = 0;
  for (size_t k = 0; k < n; ++k) {
    const double x = m.p.x[k], y = m.p.y[k], r = m.p.r[k];
    keep[k] = fr.id[k] == 1 || (x - r >= x0 && x + r <= x1 && y - r >= y0 && y + r <= y1);
    thrown += !keep[k];
  }
  remove_discs(m, keep);
  return thrown;
}

// Bonds the settling broke are flaws the rock had before the cut, not the pick's
// cracks: dropped, so that the chip and crushed-disc counts start from the settled
// block. Their contacts stay (same forces: a broken bond acts as no bond).
void drop_broken_bonds(Model& m) {
  std::vector<char> keep(m.bonds.intact.begin(), m.bonds.intact.end());
  std::vector<int32_t> bond_to(keep.size(), -1);
  int32_t kept = 0;
  for (size_t b = 0; b < keep.size(); ++b)
    if (keep[b]) bond_to[b] = kept++;
  fields::compact(m.bonds, keep);
  for (int32_t& b : m.contacts.bond)
    if (b >= 0) b = bond_to[b];
}

// Lets the bonded block relax free of every wall, so that the supports hold none of
// the stress the generation locked in (it would confine the rock near them and make
// the cut depend on the block size). Its cracks are counted, not logged as the cut's.
void settle_block(Model& m, CutSetup& s) {
  if (s.settle_steps <= 0) return;
  {
    Engine e(m);
    e.run(s.settle_steps);
  }
  s.settle_cracks = int(m.cracks.size());
  drop_broken_bonds(m);
  s.settle_loose = 0;
  for (uint32_t b : bonds_per_disc(m.bonds, m.p.size(), true)) s.settle_loose += b == 0;
  // What local damping leaves moving (it does not slow a disc with no contact: the
  // loose discs carry nearly all of it), reported and then zeroed.
  s.settle_kinetic = 0.0;
  for (size_t k = 0; k < m.p.size(); ++k) {
    s.settle_kinetic += 0.5 * m.p.m[k] * (m.p.vx[k] * m.p.vx[k] + m.p.vy[k] * m.p.vy[k]) +
                        0.5 * m.p.inertia[k] * m.p.w[k] * m.p.w[k];
    m.p.vx[k] = m.p.vy[k] = m.p.w[k] = 0.0;
    m.p.x0[k] = m.p.x[k];
    m.p.y0[k] = m.p.y[k];
  }
  m.cracks.clear();
  s.settle_thrown = drop_thrown_discs(m);
}

}  // namespace

Model build_cut_model(const Config& cfg, CutSetup& s, const RunOptions& opt) {
  Model m;
  apply_sim_keys(cfg, m.params.sim);
  m.params.materials = {s.mat};
  const Specimen sp = scene_specimen(cfg, "block.specimen_file", s.spec, opt);
  add_specimen_discs(m, sp, 0);
  double W = s.block_width, H = s.block_height;
  const uint64_t seed = static_cast<uint64_t>(cfg.integer("seed"));
  install_bonds(m, s.mat, s.spec.gap_tol * 0.5 * (s.spec.rmin + s.spec.rmax),
                seed ^ 0x9e3779b97f4a7c15ull);
  if (s.spec.width > W || s.spec.height > H) carve(m, W, -H);
  reorder_spatially(m);  // speed only: the discs of a pair close in memory
  settle_block(m, s);
  // The entry face is where the discs start; settled supports touch the block.
  double xmin = 1e300, xmax = -1e300, ymin = 1e300;
  for (size_t k = 0; k < m.p.size(); ++k) {
    xmin = std::min(xmin, m.p.x[k] - m.p.r[k]);
    xmax = std::max(xmax, m.p.x[k] + m.p.r[k]);
    ymin = std::min(ymin, m.p.y[k] - m.p.r[k]);
  }
  s.pick.tip_x += xmin - s.x_entry;
  s.x_entry = xmin;
  if (s.settle_steps > 0) {
    W = xmax;
    H = -ymin;
  }
  const int body = m.walls.group("fixed");
  m.walls.walls.push_back(fixed_segment(-0.5 * W, -H, W, -H, s.mat, body));  // bottom
  m.walls.walls.push_back(fixed_segment(W, -H, W, 0.5 * H, s.mat, body));    // far side
  const int pick = m.walls.group("pick");
  for (Wall w : make_pick(s.pick, pick)) {
    w.vx = s.speed;
    m.walls.walls.push_back(w);
  }
  const PickPoint tip = pick_tip_point(s.pick, 0.0);
  m.walls.group_refx[pick] = tip.x;
  m.walls.group_refy[pick] = tip.y;
  m.step = 0;
  m.time = 0.0;
  m.dt = 0.0;
  m.cracks.clear();
  m.need_rebuild = true;  // the pick and the fixed walls joined after the bonds
  return m;
}

}  // namespace rockcut
