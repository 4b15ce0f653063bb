// rockcut: the general scene "discs": discs listed, from CSV files and from a results
// file; walls as segments, polylines and arcs; bonds touching or from a file; the
// outputs; and the errors that name the file, the key (or row and field) and the value.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "drivers/discs_model.hpp"
#include "drivers/scene.hpp"
#include "engine/engine.hpp"
#include "io/csv_table.hpp"
#include "io/results_h5.hpp"
#include "setup/disc_source.hpp"

using namespace rockcut;
namespace fs = std::filesystem;

namespace {

struct Registered {
  Registered() { register_builtin_scenes(); }
};
const Registered registered;

const std::string kMaterial =
    "[[material]]\nname = \"glass\"\ndensity_kg_m3 = 2500\nkn_N_per_m = 1e7\n"
    "ks_N_per_m = 1e7\nfriction = 0\n";

std::string tmp(const std::string& name) {
  const std::string d = ::testing::TempDir() + "rockcut_discs_" + name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

void write(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

Config scene(const std::string& body, const std::vector<std::string>& sets = {}) {
  return load_config_text("scene = \"discs\"\nrun.steps = 10\n" + body, "test.toml", sets);
}

std::string error_of(const std::string& body, const std::vector<std::string>& sets = {}) {
  try {
    build_discs_model(scene(body, sets));
  } catch (const ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no ConfigError for:\n" << body;
  return "";
}

void expect_names(const std::string& msg, std::initializer_list<const char*> parts) {
  for (const char* p : parts)
    EXPECT_NE(msg.find(p), std::string::npos) << "'" << p << "' not in: " << msg;
}

size_t index_of(const Model& m, uint32_t id) {
  for (size_t k = 0; k < m.p.size(); ++k)
    if (m.p.id[k] == id) return k;
  ADD_FAILURE() << "no disc " << id;
  return 0;
}

}  // namespace

TEST(DiscsScene, ListedDiscsAndEveryWallShape) {
  const Model m = build_discs_model(scene(
      "disc = [{ x_mm = 1, y_mm = 2, r_mm = 0.5, vx_m_s = 3, spin_rad_s = 4, fix = \"yr\" },\n"
      "        { id = 7, x_mm = -1, y_mm = 0, r_mm = 0.25, material = \"steel\" }]\n" +
      kMaterial +
      "[[material]]\nname = \"steel\"\ndensity_kg_m3 = 7800\n"
      "[[wall]]\nshape = \"polyline\"\npoints_mm = [0, 0, 10, 0, 10, 5, 0, 5]\nclosed = true\n"
      "group = \"box\"\nfriction = 0.3\n"
      "[[wall]]\nshape = \"arc\"\ncentre_mm = [5, 5]\nradius_mm = 2\nfrom_deg = 0\nto_deg = 90\n"
      "spin_rad_s = 2\n"
      "[[wall]]\npoints_mm = [0, -1, 1, -1]\nvelocity_m_s = [0, 0.5]\npivot_mm = [3, 4]\n"));
  ASSERT_EQ(m.p.size(), 2u);
  const size_t a = index_of(m, 1), b = index_of(m, 7);
  EXPECT_DOUBLE_EQ(m.p.x[a], 1e-3);
  EXPECT_DOUBLE_EQ(m.p.vx[a], 3.0);
  EXPECT_DOUBLE_EQ(m.p.w[a], 4.0);
  EXPECT_EQ(m.p.fix[a], kFixY | kFixRot);
  EXPECT_EQ(m.p.mat[b], 1);
  EXPECT_NEAR(m.p.m[b], 7800 * M_PI * 0.25e-3 * 0.25e-3, 1e-15);
  // A closed polyline of four points makes four segments; then the arc and the segment.
  ASSERT_EQ(m.walls.walls.size(), 6u);
  EXPECT_EQ(m.walls.group_names, (std::vector<std::string>{"box", "wall2", "wall3"}));
  EXPECT_DOUBLE_EQ(m.walls.walls[3].bx, 0.0);  // closing edge back to the first point
  EXPECT_DOUBLE_EQ(m.walls.walls[3].by, 0.0);
  EXPECT_DOUBLE_EQ(m.walls.walls[0].mu, 0.3);
  EXPECT_DOUBLE_EQ(m.walls.walls[0].kn, 1e7);  // the first material's kn by default
  const Wall& arc = m.walls.walls[4];
  EXPECT_EQ(arc.shape, WallShape::kArc);
  EXPECT_NEAR(arc.a1, M_PI / 2, 1e-15);
  EXPECT_DOUBLE_EQ(arc.omega, 2.0);
  EXPECT_DOUBLE_EQ(arc.px, 5e-3);  // spins about its centre
  EXPECT_DOUBLE_EQ(m.walls.walls[5].vy, 0.5);
  EXPECT_DOUBLE_EQ(m.walls.group_refx[2], 3e-3);  // moments about the pivot
}

TEST(DiscsScene, DiscsAndBondsFromCsvFiles) {
  const std::string d = tmp("csv");
  write(d + "/discs.csv",
        "# three discs in a row, touching\nid,x_mm,y_mm,r_mm,vx_m_s,fix\n"
        "10,0,0,1,0,xy\n11,2,0,1,0.5,\n12,4,0,1,0,none\n");
  write(d + "/bonds.csv", "id_a,id_b,tn,ts\n10,11,5,6\n12,11,7,8\n");
  const std::string mat = kMaterial + "bond = \"contact\"\ntn_strength = 1\nts_strength = 1\n";
  const Model m = build_discs_model(scene("discs.file = \"" + d + "/discs.csv\"\n" +
                                          "bonds.mode = \"file\"\nbonds.file = \"" + d +
                                          "/bonds.csv\"\n" + mat));
  ASSERT_EQ(m.p.size(), 3u);
  EXPECT_EQ(m.p.fix[index_of(m, 10)], kFixX | kFixY);
  EXPECT_DOUBLE_EQ(m.p.vx[index_of(m, 11)], 0.5);
  ASSERT_EQ(m.bonds.size(), 2u);
  EXPECT_EQ(m.bonds.model, BondModel::kContact);
  EXPECT_DOUBLE_EQ(m.bonds.tn[1], 7.0);
  EXPECT_EQ(m.p.id[m.bonds.i[1]], 11u);  // stored i < j by index
  EXPECT_EQ(m.p.id[m.bonds.j[1]], 12u);
  // Every bond sits in the contact list.
  size_t listed = 0;
  for (int32_t b : m.contacts.bond) listed += b >= 0;
  EXPECT_EQ(listed, 2u);

  write(d + "/far.csv", "id_a,id_b\n10,12\n");
  expect_names(error_of("discs.file = \"" + d + "/discs.csv\"\nbonds.mode = \"file\"\n" +
                        "bonds.file = \"" + d + "/far.csv\"\n" + mat),
               {"bonds.file", "10-12", "cutoff"});
  write(d + "/bad.csv", "id,x_mm,y_mm,r_mm,colour\n1,0,0,1,red\n");
  expect_names(error_of("discs.file = \"" + d + "/bad.csv\"\n" + kMaterial),
               {"discs.file", "bad.csv:1", "colour"});
  write(d + "/badnum.csv", "x_m,y_m,r_m\n0,0,0.001\n0.01,zero,0.001\n");
  expect_names(error_of("discs.file = \"" + d + "/badnum.csv\"\n" + kMaterial),
               {"badnum.csv:3", "y_m", "zero"});
}

// Every touching pair of a hexagonal lattice is bonded: (nx - 1) ny in the rows and
// (2 nx - 1)(ny - 1) between them.
TEST(DiscsScene, TouchingBondsOfAHexLattice) {
  const int nx = 7, ny = 5;
  const std::string body =
      "lattice.kind = \"hex\"\nbonds.mode = \"touching\"\n" + kMaterial +
      "bond = \"contact\"\ntn_strength = 1e3\nts_strength = 1e3\nstrength_cov = 0.2\n";
  const Model m = build_discs_model(
      scene(body, {"lattice.nx=" + std::to_string(nx), "lattice.ny=" + std::to_string(ny)}));
  EXPECT_EQ(m.p.size(), size_t(nx * ny));
  EXPECT_EQ(m.bonds.size(), size_t((nx - 1) * ny + (2 * nx - 1) * (ny - 1)));
  // Strengths drawn from the seed: another seed, other strengths.
  const Model n = build_discs_model(scene(body, {"lattice.nx=7", "lattice.ny=5", "seed=2"}));
  EXPECT_NE(m.bonds.tn, n.bonds.tn);
}

TEST(DiscsScene, BadScenesNameTheKeyOrRow) {
  const std::string two =
      "disc = [{ x_mm = 0, y_mm = 0, r_mm = 1 }, { id = 1, x_mm = 3, "
      "y_mm = 0, r_mm = 1 }]\n";
  expect_names(error_of(two + kMaterial), {"test.toml", "disc id 1", "twice"});
  expect_names(error_of("disc = [{ x_mm = 0, y_mm = 0, r_mm = 1 }]\n"), {"material"});
  expect_names(
      error_of("disc = [{ x_mm = 0, y_mm = 0, r_mm = 1, material = \"gold\" }]\n" + kMaterial),
      {"disc[1].material", "gold"});
  expect_names(error_of(kMaterial), {"no discs"});
  expect_names(error_of("disc = [{ x_mm = 0, y_mm = 0, r_mm = 1 }]\n" + kMaterial +
                        "[[wall]]\npoints_mm = [0, 0, 1]\n"),
               {"wall[1].points_mm", "segment"});
  expect_names(error_of("disc = [{ x_mm = 0, y_mm = 0, r_mm = 1, fix = \"xz\" }]\n" + kMaterial),
               {"disc[1].fix", "xz"});
  try {
    discs_run_length(load_config_text("scene = \"discs\"\n", "len.toml", {}));
    ADD_FAILURE() << "a scene without a run length ran";
  } catch (const ConfigError& e) {
    expect_names(e.what(), {"len.toml", "run.steps", "run.time_s"});
  }
}

// A state written to results.h5 is the initial state of another run: ids, positions,
// velocities, spins, radii, materials and fixity, and the bonds intact at that frame.
TEST(DiscsScene, ResultsFrameIsTheInitialStateOfAnotherRun) {
  const std::string d = tmp("restart");
  const std::string bonded =
      kMaterial + "bond = \"contact\"\ntn_strength = 1e9\nts_strength = 1e9\n";
  const std::string body =
      "lattice.kind = \"square\"\nlattice.nx = 4\nlattice.ny = 3\n"
      "lattice.velocity_m_s = [0.1, 0]\nlattice.fix = \"r\"\nbonds.mode = \"touching\"\n"
      "sim.damping = \"none\"\n" +
      bonded;
  const Config first = scene(body, {"run.steps=300", "output.state_at_steps=[100]"});
  RunOptions o;
  o.out_dir = d + "/first";
  o.quiet = true;
  ASSERT_EQ(run_scene(first, o), 0);
  const ResultsState st = read_results_state(d + "/first/results.h5", 1);  // step 100
  EXPECT_EQ(st.step, 100);
  ASSERT_EQ(st.discs.size(), 12u);
  EXPECT_EQ(st.bonds.size(), size_t(3 * 3 + 4 * 2));
  const Config second =
      scene("discs.file = \"" + d + "/first/results.h5\"\ndiscs.frame = 1\n" +
            "bonds.mode = \"file\"\nbonds.file = \"" + d + "/first/results.h5\"\n" + bonded);
  const Model m = build_discs_model(second);
  const ResultsReader rd(d + "/first/results.h5");
  const ResultsFrame fr = rd.frame(1);
  ASSERT_EQ(m.p.size(), fr.id.size());
  for (size_t s = 0; s < fr.id.size(); ++s) {
    const size_t k = index_of(m, fr.id[s]);
    EXPECT_EQ(m.p.x[k], fr.x[s]);
    EXPECT_EQ(m.p.vy[k], fr.vy[s]);
    EXPECT_EQ(m.p.w[k], fr.w[s]);
    EXPECT_EQ(m.p.r[k], fr.r[s]);
    EXPECT_EQ(m.p.fix[k], kFixRot);
  }
  EXPECT_EQ(m.bonds.size(), st.bonds.size());
  EXPECT_EQ(rd.material_names(), std::vector<std::string>{"glass"});
  expect_names(
      error_of("discs.file = \"" + d + "/first/results.h5\"\n" + kMaterial, {"discs.frame=9"}),
      {"discs.file", "frame 9", "has 3"});
}

// The outputs of a head-on collision: a trajectory row per traced disc and step, and the
// force on every wall group by name; a wall with move_until_s stops.
TEST(DiscsScene, TrajectoryAndWallOutputs) {
  const std::string d = tmp("outputs");
  const Config c = scene(
      "disc = [{ x_mm = -1.1, y_mm = 0, r_mm = 1, vx_m_s = 1 }, { x_mm = 1.1, y_mm = 0, "
      "r_mm = 1, vx_m_s = -1 }]\noutput.trajectory_ids = [2]\noutput.walls_every = 5\n" +
          kMaterial +
          "[[wall]]\npoints_mm = [-5, -3, 5, -3]\nvelocity_m_s = [0, 1]\nmove_until_s = 1e-5\n"
          "group = \"lid\"\n",
      {"run.steps=40", "sim.damping=none"});
  RunOptions o;
  o.out_dir = d;
  o.quiet = true;
  ASSERT_EQ(run_scene(c, o), 0);
  const CsvTable tr(d + "/trajectory.csv");
  EXPECT_EQ(tr.rows(), 41u);  // steps 0..40 of disc 2
  EXPECT_EQ(tr.id(0, "id"), 2u);
  EXPECT_DOUBLE_EQ(tr.number(0, "vx_m_s"), -1.0);
  const CsvTable w(d + "/walls.csv");
  EXPECT_TRUE(w.has("lid_fy_N"));
  EXPECT_EQ(w.rows(), 9u);  // steps 0, 5, ..., 40
  const ResultsReader rd(d + "/results.h5");
  const ResultsFrame last = rd.frame(rd.frames() - 1);
  // It moved at 1 m/s up to the first step at or past 1e-5 s (the first: dt > 1e-5), then stood.
  const double t1 = tr.number(1, "time_s");
  ASSERT_GT(t1, 1e-5);
  EXPECT_NEAR(last.walls[0].ay + 3e-3, t1, 1e-12);
}

// output.energy: the budget's columns in history.csv and its terms in summary.json; a
// frictional, damped impact on a wall closes it (input = stored + dissipated) to the
// scheme's error; without the key neither appears.
TEST(DiscsScene, EnergyBudgetIsReportedAndCloses) {
  const std::string d = tmp("energy");
  const std::string body =
      "disc = [{ x_mm = 0, y_mm = 1.05, r_mm = 1, vx_m_s = 0.5, vy_m_s = -1, spin_rad_s = 200 }]\n"
      "sim.gravity_m_s2 = [0, -9.81]\nsim.dt_safety = 0.1\n" +
      kMaterial +
      "[[wall]]\npoints_mm = [-10, 0, 10, 0]\nvelocity_m_s = [0, 0.2]\nfriction = 0.3\n";
  RunOptions o;
  o.out_dir = d + "/on";
  o.quiet = true;
  ASSERT_EQ(
      run_scene(scene(body, {"run.steps=4000", "output.energy=true", "material[1].friction=0.3"}),
                o),
      0);
  std::ifstream in(d + "/on/summary.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  ASSERT_TRUE(j.contains("energy"));
  const nlohmann::json& e = j["energy"];
  for (const char* k : {"boundary_work_J", "body_work_J", "kinetic_translation_J",
                        "kinetic_rotation_J", "strain_contacts_J", "strain_walls_J", "slip_J",
                        "local_damping_J", "dashpot_J", "bond_break_J", "balance_error_J"})
    EXPECT_TRUE(e.contains(k)) << k;
  EXPECT_GT(e["slip_J"].get<double>(), 0.0);           // it slid while spinning
  EXPECT_GT(e["local_damping_J"].get<double>(), 0.0);  // the default damping
  EXPECT_NE(e["body_work_J"].get<double>(), 0.0);      // gravity worked on it
  EXPECT_NE(e["boundary_work_J"].get<double>(), 0.0);  // the floor moves
  const double scale = e["body_work_J"].get<double>() +
                       std::fabs(e["boundary_work_J"].get<double>()) +
                       e["stored_at_reference_J"].get<double>();
  EXPECT_LT(std::fabs(e["balance_error_J"].get<double>()), 1e-3 * scale);
  const CsvTable h(d + "/on/history.csv");
  EXPECT_TRUE(h.has("balance_error_J"));
  EXPECT_TRUE(h.has("slip_J"));
  o.out_dir = d + "/off";
  ASSERT_EQ(run_scene(scene(body, {"run.steps=100"}), o), 0);
  EXPECT_FALSE(CsvTable(d + "/off/history.csv").has("balance_error_J"));
}
