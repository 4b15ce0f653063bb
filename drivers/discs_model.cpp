// rockcut: building the model of a "discs" scene.
#include "drivers/discs_model.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <random>
#include <unordered_map>

#include "drivers/scene.hpp"
#include "engine/neighbor.hpp"
#include "engine/scratch.hpp"
#include "setup/bonds.hpp"
#include "setup/disc_source.hpp"
#include "setup/lattice.hpp"
#include "setup/material_io.hpp"
#include "setup/specimen.hpp"

namespace rockcut {
namespace {

constexpr double kMm = 1e-3;

Material material_of(const TableRow& row) {
  Material mat;
  if (row.has("file")) {
    const std::string& f = row.str("file");
    try {
      mat = load_material(std::filesystem::exists(f) ? f : find_material(f));
    } catch (const std::exception& e) {
      row.fail("file", e.what());
    }
  }
  mat.name = row.str("name");
  // A field given here overrides the file; without a file the defaults apply.
  auto take = [&](const char* f, double& v) {
    if (!row.has("file") || row.has(f)) v = row.num(f);
  };
  take("density_kg_m3", mat.density);
  take("kn_N_per_m", mat.kn);
  take("ks_N_per_m", mat.ks);
  take("friction", mat.mu);
  if (!row.has("file") || row.has("bond")) {
    const std::string& b = row.str("bond");
    mat.bond = b == "contact"    ? BondModel::kContact
               : b == "parallel" ? BondModel::kParallel
                                 : BondModel::kNone;
  }
  const bool pb = mat.bond == BondModel::kParallel;
  const double cov = row.num("strength_cov");
  take("tn_strength", pb ? mat.pb_tn_mean : mat.tn_mean);
  take("ts_strength", pb ? mat.pb_ts_mean : mat.ts_mean);
  if (!row.has("file") || row.has("strength_cov")) {
    (pb ? mat.pb_tn_std : mat.tn_std) = cov * (pb ? mat.pb_tn_mean : mat.tn_mean);
    (pb ? mat.pb_ts_std : mat.ts_std) = cov * (pb ? mat.pb_ts_mean : mat.ts_mean);
  }
  take("pb_lambda", mat.pb_lambda);
  take("pb_kn_Pa_per_m", mat.pb_kn);
  take("pb_ks_Pa_per_m", mat.pb_ks);
  if (!(mat.kn > 0)) row.fail("kn_N_per_m", "must be > 0");
  if (pb && !(mat.pb_kn > 0 && mat.pb_ks > 0))
    row.fail("pb_kn_Pa_per_m", "a parallel-bonded material needs pb_kn and pb_ks > 0");
  return mat;
}

// Walls a [[wall]] row makes: a polyline one per edge.
size_t wall_parts(const TableRow& row) {
  if (row.str("shape") != "polyline") return 1;
  const size_t n = row.list("points_mm").size() / 2;
  return n < 2 ? 0 : n - 1 + (row.flag("closed") && n > 2);
}

struct Builder {
  const Config& cfg;
  Model m;
  std::map<std::string, uint16_t> mat_index;
  std::unordered_map<uint32_t, size_t> by_id;

  explicit Builder(const Config& c) : cfg(c) {}

  uint16_t material(const std::string& name, const std::function<void(const std::string&)>& fail) {
    if (name.empty()) return 0;
    auto it = mat_index.find(name);
    if (it == mat_index.end()) fail("no [[material]] named '" + name + "'");
    return it->second;
  }

  void materials() {
    const auto& rows = cfg.rows("material");
    if (rows.empty()) cfg.fail("scene", "a discs scene needs at least one [[material]]");
    for (const TableRow& row : rows) {
      if (mat_index.count(row.str("name"))) row.fail("name", "a second material of this name");
      if (m.params.materials.size() >= 65535) row.fail("name", "too many materials");
      mat_index[row.str("name")] = uint16_t(m.params.materials.size());
      m.params.materials.push_back(material_of(row));
    }
  }

  size_t add(const DiscRecord& d, uint16_t mat) {
    const size_t k =
        m.p.add(d.x, d.y, d.r, m.params.materials[mat].density, m.params.sim.thickness, mat);
    m.p.vx[k] = d.vx;
    m.p.vy[k] = d.vy;
    m.p.w[k] = d.w;
    m.p.fix[k] = d.fix;
    m.p.id[k] = d.id;
    return k;
  }

  void listed_discs() {
    const auto& rows = cfg.rows("disc");
    for (size_t q = 0; q < rows.size(); ++q) {
      const TableRow& row = rows[q];
      DiscRecord d;
      d.id = row.integer("id") > 0 ? uint32_t(row.integer("id")) : uint32_t(q + 1);
      d.x = row.num("x_mm") * kMm;
      d.y = row.num("y_mm") * kMm;
      d.r = row.num("r_mm") * kMm;
      d.vx = row.num("vx_m_s");
      d.vy = row.num("vy_m_s");
      d.w = row.num("spin_rad_s");
      try {
        d.fix = parse_fixity(row.str("fix"));
      } catch (const std::invalid_argument& e) {
        row.fail("fix", e.what());
      }
      add(d, material(row.str("material"), [&](const std::string& w) { row.fail("material", w); }));
    }
  }

  bool is_results(const std::string& path) const {
    const std::string ext = std::filesystem::path(path).extension().string();
    return ext == ".h5" || ext == ".hdf5";
  }

  void file_discs() {
    const std::string& path = cfg.str("discs.file");
    if (path.empty()) return;
    std::vector<DiscRecord> discs;
    try {
      discs = is_results(path) ? read_results_state(path, cfg.integer("discs.frame")).discs
                               : read_disc_csv(path);
    } catch (const std::exception& e) {
      cfg.fail("discs.file", e.what());
    }
    for (const DiscRecord& d : discs)
      add(d, material(d.material, [&](const std::string& w) {
            cfg.fail("discs.file", "disc " + std::to_string(d.id) + ": " + w);
          }));
  }

  uint32_t next_id() const {
    uint32_t id = 0;
    for (uint32_t v : m.p.id) id = std::max(id, v);
    return id + 1;
  }

  void lattice_discs() {
    const std::string& kind = cfg.str("lattice.kind");
    if (kind == "none") return;
    LatticeSpec ls;
    ls.hex = kind == "hex";
    ls.nx = int(cfg.integer("lattice.nx"));
    ls.ny = int(cfg.integer("lattice.ny"));
    const double r = cfg.num("lattice.r_mm") * kMm;
    ls.spacing = cfg.num("lattice.spacing_mm") > 0 ? cfg.num("lattice.spacing_mm") * kMm : 2 * r;
    const auto& o = cfg.list("lattice.origin_mm");
    const auto& v = cfg.list("lattice.velocity_m_s");
    if (o.size() != 2) cfg.fail("lattice.origin_mm", "expected two numbers (x, y)");
    if (v.size() != 2) cfg.fail("lattice.velocity_m_s", "expected two numbers (vx, vy)");
    ls.x0 = o[0] * kMm;
    ls.y0 = o[1] * kMm;
    ls.jitter = cfg.num("lattice.jitter");
    const uint16_t mat = material(cfg.str("lattice.material"),
                                  [&](const std::string& w) { cfg.fail("lattice.material", w); });
    uint8_t fix = kFree;
    try {
      fix = parse_fixity(cfg.str("lattice.fix"));
    } catch (const std::invalid_argument& e) {
      cfg.fail("lattice.fix", e.what());
    }
    const std::vector<double> xy = lattice_centres(ls, uint64_t(cfg.integer("seed")));
    // Directions from their own stream, so that the jitter does not depend on the speeds.
    std::mt19937_64 dir_rng(uint64_t(cfg.integer("seed")) ^ 0x5eed5eed5eed5eedull);
    const double speed = cfg.num("lattice.random_speed_m_s");
    uint32_t id = next_id();
    for (size_t k = 0; k + 1 < xy.size(); k += 2) {
      DiscRecord d;
      d.id = id++;
      d.x = xy[k];
      d.y = xy[k + 1];
      d.r = r;
      d.vx = v[0];
      d.vy = v[1];
      if (speed > 0) {
        const double a = 2 * M_PI * uniform01(dir_rng());
        d.vx += speed * std::cos(a);
        d.vy += speed * std::sin(a);
      }
      d.fix = fix;
      add(d, mat);
    }
  }

  void packed_discs() {
    if (cfg.str("packing.kind") == "none") return;
    SpecimenSpec sp;
    sp.shape = SpecimenShape::kRectangle;
    const auto& o = cfg.list("packing.origin_mm");
    if (o.size() != 2) cfg.fail("packing.origin_mm", "expected two numbers (x, y)");
    sp.x0 = o[0] * kMm;
    sp.y0 = o[1] * kMm;
    sp.width = cfg.num("packing.width_mm") * kMm;
    sp.height = cfg.num("packing.height_mm") * kMm;
    sp.rmin = cfg.num("packing.rmin_mm") * kMm;
    sp.rmax = cfg.num("packing.rmax_mm") * kMm;
    sp.porosity = cfg.num("packing.porosity");
    const uint16_t mat = material(cfg.str("packing.material"),
                                  [&](const std::string& w) { cfg.fail("packing.material", w); });
    sp.density = m.params.materials[mat].density;
    Specimen s;
    try {
      s = make_specimen(sp, uint64_t(cfg.integer("seed")));
    } catch (const std::exception& e) {
      cfg.fail("packing.kind", e.what());
    }
    uint32_t id = next_id();
    for (size_t k = 0; k < s.size(); ++k) {
      DiscRecord d;
      d.id = id++;
      d.x = s.x[k];
      d.y = s.y[k];
      d.r = s.r[k];
      add(d, mat);
    }
  }

  void check_ids() {
    for (size_t k = 0; k < m.p.size(); ++k)
      if (!by_id.emplace(m.p.id[k], k).second)
        cfg.fail("disc", "disc id " + std::to_string(m.p.id[k]) +
                             " is given twice (listed discs, discs.file and the generators share "
                             "one id space)");
    if (m.p.size() == 0)
      cfg.fail("disc",
               "no discs: list [[disc]] rows, name a discs.file or set lattice.kind or "
               "packing.kind");
  }

  void walls();
  void bonds();
  void file_bonds();
};

void Builder::walls() {
  const auto& rows = cfg.rows("wall");
  for (size_t q = 0; q < rows.size(); ++q) {
    const TableRow& row = rows[q];
    Wall w;
    const std::string& shape = row.str("shape");
    const auto& v = row.list("velocity_m_s");
    if (v.size() != 2) row.fail("velocity_m_s", "expected two numbers (vx, vy)");
    w.vx = v[0];
    w.vy = v[1];
    w.omega = row.num("spin_rad_s");
    w.mu = row.num("friction");
    w.kn = row.num("kn_N_per_m") > 0 ? row.num("kn_N_per_m") : m.params.materials[0].kn;
    w.ks = row.num("ks_N_per_m") > 0 ? row.num("ks_N_per_m") : w.kn;
    std::string group = row.str("group");
    if (group.empty()) group = "wall" + std::to_string(q + 1);
    for (char c : group)
      if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '-')
        row.fail("group", "use letters, digits, _ and - (it names walls.csv columns)");
    const bool first_of_group = std::find(m.walls.group_names.begin(), m.walls.group_names.end(),
                                          group) == m.walls.group_names.end();
    w.group = m.walls.group(group);
    const auto& piv = row.list("pivot_mm");
    if (!piv.empty() && piv.size() != 2) row.fail("pivot_mm", "expected [] or two numbers (x, y)");
    std::vector<Wall> parts;
    if (shape == "arc") {
      const auto& c = row.list("centre_mm");
      if (c.size() != 2) row.fail("centre_mm", "expected two numbers (x, y)");
      if (!(row.num("radius_mm") > 0)) row.fail("radius_mm", "an arc needs a radius > 0");
      const double a0 = row.num("from_deg"), a1 = row.num("to_deg");
      if (!(a1 > a0 && a1 - a0 <= 360)) row.fail("to_deg", "must exceed from_deg by 360 at most");
      w.shape = WallShape::kArc;
      w.cx = c[0] * kMm;
      w.cy = c[1] * kMm;
      w.rho = row.num("radius_mm") * kMm;
      w.a0 = a0 * M_PI / 180;
      w.a1 = a1 * M_PI / 180;
      w.px = w.cx;
      w.py = w.cy;
      parts.push_back(w);
    } else {
      const auto& p = row.list("points_mm");
      const bool seg = shape == "segment";
      if (seg ? p.size() != 4 : (p.size() < 4 || p.size() % 2))
        row.fail("points_mm", seg ? "a segment needs [x0, y0, x1, y1]"
                                  : "a polyline needs two or more points [x0, y0, x1, y1, ...]");
      const size_t n = p.size() / 2, edges = wall_parts(row);
      w.px = p[0] * kMm;
      w.py = p[1] * kMm;
      for (size_t e = 0; e < edges; ++e) {
        w.ax = p[2 * e] * kMm;
        w.ay = p[2 * e + 1] * kMm;
        w.bx = p[2 * ((e + 1) % n)] * kMm;
        w.by = p[2 * ((e + 1) % n) + 1] * kMm;
        if (w.ax == w.bx && w.ay == w.by) row.fail("points_mm", "two consecutive points coincide");
        parts.push_back(w);
      }
    }
    for (Wall& part : parts) {
      if (!piv.empty()) part.px = piv[0] * kMm, part.py = piv[1] * kMm;
      m.walls.walls.push_back(part);
    }
    // Moments of a group are taken about its first wall's pivot.
    if (first_of_group) {
      m.walls.group_refx[w.group] = parts[0].px;
      m.walls.group_refy[w.group] = parts[0].py;
    }
  }
}

uint64_t next_mt(void* s) { return (*static_cast<std::mt19937_64*>(s))(); }

void Builder::bonds() {
  const std::string& mode = cfg.str("bonds.mode");
  if (mode != "file" && !cfg.str("bonds.file").empty())
    cfg.fail("bonds.file", "used only with bonds.mode = \"file\"");
  if (mode == "none") return;
  if (mode == "file") return file_bonds();
  double rmean = 0;
  for (double r : m.p.r) rmean += r / double(m.p.size());
  const double tol = cfg.num("bonds.gap_mm") > 0 ? cfg.num("bonds.gap_mm") * kMm : 1e-4 * rmean;
  bool any = false;
  for (const Material& mat : m.params.materials) {
    if (mat.bond == BondModel::kNone) continue;
    any = true;
    try {
      install_bonds(m, mat, tol, uint64_t(cfg.integer("seed")));
    } catch (const std::exception& e) {
      cfg.fail("bonds.mode", e.what());
    }
  }
  if (!any) cfg.fail("bonds.mode", "no [[material]] has a bond model (bond = contact or parallel)");
}

// Bonds between the discs a file names; strengths from the file, else drawn from the
// material of the pair's first disc.
void Builder::file_bonds() {
  const std::string& path = cfg.str("bonds.file");
  if (path.empty()) cfg.fail("bonds.mode", "bonds.mode = \"file\" needs a bonds.file");
  std::vector<BondRecord> recs;
  try {
    recs = is_results(path) ? read_results_state(path, cfg.integer("discs.frame")).bonds
                            : read_bond_csv(path);
  } catch (const std::exception& e) {
    cfg.fail("bonds.file", e.what());
  }
  auto bad = [&](const BondRecord& r, const std::string& why) {
    cfg.fail("bonds.file", "bond " + std::to_string(r.a) + "-" + std::to_string(r.b) + ": " + why);
  };
  if (m.skin <= 0.0) {
    double rmax = 0.0;
    for (double r : m.p.r) rmax = std::max(rmax, r);
    m.skin = m.params.sim.skin_fraction * rmax;
  }
  Scratch scratch;
  rebuild_neighbours(m, scratch);
  ContactList& c = m.contacts;
  // Each pair of the list by its discs (the list orders a pair by id, not by index).
  std::unordered_map<uint64_t, size_t> pair_of;
  for (size_t k = 0; k < c.size(); ++k) pair_of.emplace(pair_key(c.i[k], c.j[k]), k);
  std::mt19937_64 rng(uint64_t(cfg.integer("seed")));
  BondState& b = m.bonds;
  for (const BondRecord& r : recs) {
    auto ia = by_id.find(r.a), ib = by_id.find(r.b);
    if (ia == by_id.end() || ib == by_id.end()) bad(r, "no disc of that id in the scene");
    auto it = pair_of.find(pair_key(uint32_t(ia->second), uint32_t(ib->second)));
    if (it == pair_of.end())
      it = pair_of.find(pair_key(uint32_t(ib->second), uint32_t(ia->second)));
    if (it == pair_of.end())
      bad(r, "the discs are not within the neighbour cutoff (r_a + r_b + skin) of each other");
    const size_t k = it->second;
    const uint32_t i = c.i[k], j = c.j[k];
    const Material& mat = m.params.materials[m.p.mat[i]];
    if (mat.bond == BondModel::kNone) bad(r, "material '" + mat.name + "' has no bond model");
    if (b.size() > 0 && b.model != mat.bond) bad(r, "one bond model per scene");
    b.model = mat.bond;
    if (c.bond[k] >= 0) bad(r, "listed twice");
    const bool pb = mat.bond == BondModel::kParallel;
    if (!(r.tn > 0) &&
        !((pb ? mat.pb_tn_mean : mat.tn_mean) > 0 && (pb ? mat.pb_ts_mean : mat.ts_mean) > 0))
      bad(r, "no strengths in the file and none in material '" + mat.name +
                 "' (tn_strength, ts_strength)");
    c.bond[k] = int32_t(b.size());
    const double tn = r.tn > 0 ? r.tn
                               : truncated_normal(pb ? mat.pb_tn_mean : mat.tn_mean,
                                                  pb ? mat.pb_tn_std : mat.tn_std, next_mt, &rng);
    b.add(i, j, tn,
          r.ts > 0 ? r.ts
                   : truncated_normal(pb ? mat.pb_ts_mean : mat.ts_mean,
                                      pb ? mat.pb_ts_std : mat.ts_std, next_mt, &rng));
  }
  m.need_rebuild = true;
}

}  // namespace

std::vector<double> discs_wall_stop_times(const Config& cfg) {
  std::vector<double> out;
  for (const TableRow& row : cfg.rows("wall"))
    out.insert(out.end(), wall_parts(row), row.num("move_until_s"));
  return out;
}

RunLength discs_run_length(const Config& cfg) {
  RunLength r;
  r.steps = cfg.integer("run.steps");
  r.time = cfg.num("run.time_s");
  if ((r.steps > 0) == (r.time > 0))
    cfg.fail("run.steps", "give exactly one of run.steps and run.time_s (> 0)");
  return r;
}

Model build_discs_model(const Config& cfg) {
  Builder b(cfg);
  apply_sim_keys(cfg, b.m.params.sim);
  b.m.rng.seed(uint64_t(cfg.integer("seed")));
  b.materials();
  b.listed_discs();
  b.file_discs();
  b.lattice_discs();
  b.packed_discs();
  b.check_ids();
  b.walls();
  b.bonds();
  return std::move(b.m);
}

}  // namespace rockcut
