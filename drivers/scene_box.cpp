// rockcut: the "box" scene: discs on a jittered triangular lattice in a walled box,
// optionally bonded and compressed by the top wall. It exercises every engine stage
// without a calibrated rock, and is the engine's benchmark scene.
#include "drivers/scene_box.hpp"

#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>

#include "drivers/energy_report.hpp"
#include "drivers/scene.hpp"
#include "drivers/scene_specimen.hpp"
#include "engine/engine.hpp"
#include "engine/order.hpp"
#include "kernels/contact_laws.hpp"

namespace rockcut {
namespace {

Schema box_schema() {
  return {
      {"box.width_mm", KeyType::kFloat, "40", "mm", "box width", 0.01, 1e5},
      {"box.height_mm", KeyType::kFloat, "40", "mm", "box height", 0.01, 1e5},
      {"box.rmin_mm", KeyType::kFloat, "0.25", "mm", "smallest disc radius", 1e-4, 1e3},
      {"box.rmax_mm", KeyType::kFloat, "0.375", "mm", "largest disc radius", 1e-4, 1e3},
      {"box.area_fraction", KeyType::kFloat, "0.85", "", "target area fraction of the lattice", 0.1,
       0.95},
      {"box.walls", KeyType::kBool, "true", "", "enclose the discs in four walls"},
      {"box.top_speed_m_s", KeyType::kFloat, "0", "m/s",
       "downward speed of the top wall (compression)", 0, 100},
      {"box.speed_m_s", KeyType::kFloat, "0", "m/s", "random initial disc speed", 0, 1e3},
      {"box.steps", KeyType::kInt, "2000", "steps", "steps to run", 0, 1e10},
      {"box.relax_steps", KeyType::kInt, "500", "steps",
       "damped steps before bonding, to remove lattice overlaps", 0, 1e9},
      {"box.bond",
       KeyType::kString,
       "none",
       "",
       "bond model installed after relaxing",
       -1e308,
       1e308,
       {"none", "contact", "parallel"}},
      {"box.density_kg_m3", KeyType::kFloat, "2700", "kg/m^3", "disc density", 1, 1e5},
      {"box.kn_N_per_m", KeyType::kFloat, "1e9", "N/m", "particle normal stiffness", 1, 1e16},
      {"box.kn_over_ks", KeyType::kFloat, "2.5", "", "particle stiffness ratio kn/ks", 0.1, 100},
      {"box.friction", KeyType::kFloat, "0.5", "", "friction coefficient", 0, 100},
      {"box.tn_N", KeyType::kFloat, "1e4", "N",
       "mean bond normal strength (force; stress in Pa for parallel bonds)", 0, 1e20},
      {"box.ts_N", KeyType::kFloat, "1e4", "N",
       "mean bond shear strength (force; stress in Pa for parallel bonds)", 0, 1e20},
      {"box.strength_cov", KeyType::kFloat, "0.25", "", "bond strength deviation / mean", 0, 10},
      {"box.pb_lambda", KeyType::kFloat, "1.0", "", "parallel bond radius multiplier", 0.01, 1},
      {"box.wall_kn_N_per_m", KeyType::kFloat, "1e9", "N/m", "wall stiffness (normal and shear)", 1,
       1e16},
  };
}

// Truncated normal: redraw until positive (docs/dev/model.md, "Contact bond"), with a
// seeded generator.
double draw_positive(std::mt19937_64& rng, double mean, double sd) {
  if (sd <= 0.0 || mean <= 0.0) return std::max(mean, 0.0);
  std::normal_distribution<double> nd(mean, sd);
  for (int k = 0; k < 1000; ++k) {
    const double v = nd(rng);
    if (v > 0.0) return v;
  }
  return mean;
}

Wall make_segment(double ax, double ay, double bx, double by, double k, int group) {
  Wall w;
  w.ax = ax;
  w.ay = ay;
  w.bx = bx;
  w.by = by;
  w.kn = w.ks = k;
  w.group = group;
  return w;
}

void build_box(const Config& cfg, Model& m, double max_discs) {
  const double W = cfg.num("box.width_mm") * 1e-3, H = cfg.num("box.height_mm") * 1e-3;
  const double rmin = cfg.num("box.rmin_mm") * 1e-3, rmax = cfg.num("box.rmax_mm") * 1e-3;
  if (rmin > rmax) cfg.fail("box.rmin_mm", "larger than box.rmax_mm");
  Material mat;
  mat.density = cfg.num("box.density_kg_m3");
  mat.kn = cfg.num("box.kn_N_per_m");
  mat.ks = mat.kn / cfg.num("box.kn_over_ks");
  mat.mu = cfg.num("box.friction");
  m.params.materials = {mat};
  m.rng.seed(static_cast<uint64_t>(cfg.integer("seed")));
  // Lattice spacing that gives the target area fraction for the mean r^2.
  const double er2 = (rmin * rmin + rmin * rmax + rmax * rmax) / 3.0;
  const double s = 2.0 * std::sqrt(0.9069 * er2 / cfg.num("box.area_fraction"));
  // The lattice's size before it is built: a box of 10^12 discs is refused, not allocated.
  const double rows = std::floor(std::max(0.0, H - 2 * rmax) / (s * 0.8660254037844386)) + 1;
  const double cols = std::floor(std::max(0.0, W - 2 * rmax) / s) + 1;
  check_scene_size(cfg, "the box", rows * cols, max_discs);
  std::uniform_real_distribution<double> ur(rmin, rmax), uj(-0.05 * s, 0.05 * s);
  std::uniform_real_distribution<double> ua(0, 2 * M_PI);
  const double speed = cfg.num("box.speed_m_s");
  int row = 0;
  for (double y = rmax; y <= H - rmax; y += s * 0.8660254037844386, ++row)
    for (double x = rmax + (row % 2) * 0.5 * s; x <= W - rmax; x += s) {
      // The draws in a fixed order (a call's arguments have none, and GCC and clang differ),
      // the order GCC gave them, so that a seed's packing is what it was.
      const double r = ur(m.rng), dy = uj(m.rng), dx = uj(m.rng);
      const size_t k = m.p.add(x + dx, y + dy, r, mat.density, m.params.sim.thickness, 0);
      const double a = ua(m.rng);
      m.p.vx[k] = speed * std::cos(a);
      m.p.vy[k] = speed * std::sin(a);
    }
  if (m.p.size() == 0) cfg.fail("box.width_mm", "box too small for one disc");
  if (cfg.flag("box.walls")) {
    const double k = cfg.num("box.wall_kn_N_per_m");
    const int g = m.walls.group("box"), top = m.walls.group("top");
    m.walls.walls.push_back(make_segment(0, 0, W, 0, k, g));
    m.walls.walls.push_back(make_segment(W, 0, W, H, k, g));
    m.walls.walls.push_back(make_segment(0, H, 0, 0, k, g));
    Wall t = make_segment(W, H, 0, H, k, top);
    m.walls.walls.push_back(t);
  }
}

// Bonds every touching (or nearly touching) pair of the relaxed packing.
void bond_box(const Config& cfg, Model& m) {
  const std::string& kind = cfg.str("box.bond");
  if (kind == "none") return;
  Material& mat = m.params.materials[0];
  const double cov = cfg.num("box.strength_cov");
  mat.bond = kind == "contact" ? BondModel::kContact : BondModel::kParallel;
  mat.pb_lambda = cfg.num("box.pb_lambda");
  mat.pb_kn = mat.kn / (2.0 * cfg.num("box.rmax_mm") * 1e-3 * m.params.sim.thickness);
  mat.pb_ks = mat.pb_kn / cfg.num("box.kn_over_ks");
  BondState& b = m.bonds;
  b = BondState{};
  b.model = mat.bond;
  ContactList& c = m.contacts;
  for (size_t k = 0; k < c.size(); ++k) {
    const uint32_t i = c.i[k], j = c.j[k];
    const double gap = std::hypot(m.p.x[j] - m.p.x[i], m.p.y[j] - m.p.y[i]) - m.p.r[i] - m.p.r[j];
    if (gap > 1e-3 * std::min(m.p.r[i], m.p.r[j])) continue;
    c.bond[k] = static_cast<int32_t>(b.i.size());
    const double tn = draw_positive(m.rng, cfg.num("box.tn_N"), cov * cfg.num("box.tn_N"));
    b.add(i, j, tn, draw_positive(m.rng, cfg.num("box.ts_N"), cov * cfg.num("box.ts_N")));
  }
}

}  // namespace

Model build_box_model(const Config& cfg, double max_discs) {
  Model m;
  apply_sim_keys(cfg, m.params.sim);
  build_box(cfg, m, max_discs);
  {
    // Relax the lattice overlaps with strong local damping before anything else.
    const SimParams keep = m.params.sim;
    m.params.sim.damping = DampingKind::kLocal;
    m.params.sim.local_damping = 0.9;
    Engine relax(m);
    relax.run(cfg.integer("box.relax_steps"));
    m.params.sim = keep;
    m.p.x0 = m.p.x;
    m.p.y0 = m.p.y;
  }
  bond_box(cfg, m);
  for (Wall& w : m.walls.walls)
    if (m.walls.group_names[w.group] == "top") w.vy = -cfg.num("box.top_speed_m_s");
  m.step = 0;
  m.time = 0.0;
  m.dt = 0.0;
  m.cracks.clear();
  reorder_spatially(m);  // speed only: the discs of a pair close in memory
  return m;
}

namespace {

int run_box(const Config& cfg, const RunOptions& opt) {
  Model m = build_box_model(cfg, opt.max_discs);
  Engine e(m);
  const int64_t steps = cfg.integer("box.steps"), every = cfg.integer("output.history_every");
  std::vector<std::vector<double>> hist;
  EnergyReport energy;
  const auto t0 = std::chrono::steady_clock::now();
  for (int64_t s = 0; s < steps; ++s) {
    e.step();
    energy.after_step(m);
    if (m.step % every == 0 || s + 1 == steps) {
      size_t tens = 0;
      for (auto& c : m.cracks) tens += c.type == CrackType::kTensile;
      const int top = m.walls.empty() ? -1 : m.walls.group("top");
      hist.push_back({double(m.step), m.time, kinetic_energy(m.p), strain_energy(m),
                      top >= 0 ? m.walls.group_fy[top] : 0.0, double(tens),
                      double(m.cracks.size() - tens)});
      if (m.params.sim.energy) {
        const std::vector<double> er = energy.row(m);
        hist.back().insert(hist.back().end(), er.begin(), er.end());
      }
    }
  }
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  nlohmann::json j = base_summary(cfg, m, wall_s, steps);
  j["stage_seconds"] = stage_seconds(e.times());
  j["kinetic_energy_J"] = kinetic_energy(m.p);
  j["strain_energy_J"] = strain_energy(m);
  j["state_hash"] = state_hash(m);
  std::vector<std::string> names = {"step",          "time_s",  "kinetic_J", "strain_J",
                                    "top_wall_fy_N", "tensile", "shear"};
  if (m.params.sim.energy) {
    j["energy"] = energy.summary(m);
    for (const std::string& c : EnergyReport::columns()) names.push_back(c);
  }
  write_csv(opt.out_dir, "history.csv", names, hist);
  write_json(opt.out_dir, "summary.json", j);
  if (!opt.quiet)
    std::printf("box: %zu discs, %lld steps in %.2f s (%.3g particle-steps/s), %zu cracks\n",
                m.p.size(), static_cast<long long>(steps), wall_s,
                j["particle_steps_per_s"].get<double>(), m.cracks.size());
  return 0;
}

}  // namespace

void register_box_scene() {
  register_scene_type({"box",
                       "discs in a walled box; optionally bonded and compressed",
                       box_schema(),
                       run_box,
                       {"output.checkpoint_every", "output.checkpoint_every_s"}});
}

}  // namespace rockcut
