// Dynamic similarity of the bonded-disc cut, an exact analytical result: scale every
// stiffness and every bond strength by lambda (density unchanged) and the equations of
// motion m x'' = lambda F(x) have the solution x(sqrt(lambda) t). A pick moving sqrt(lambda)
// times faster therefore sees the same cut, penetration for penetration: the same cracks
// at the same places and every force times lambda. With lambda = 1/4 every scaling is a
// power of two, so the two runs must agree bit for bit (the timestep estimate, the local
// damping and the bond tests are all scale-free). This is why rocks whose micro parameters
// differ only by a common factor (the paper's Table 1) cannot differ in their crack
// pattern at quasi-static speed (docs/findings/studies.md).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

// prov5 (tests/data/prov5.toml) with its stiffness and strengths multiplied by k_scale
// and s_scale; every product below is exact in binary for the scales used.
std::string write_material(const std::string& path, double k_scale, double s_scale) {
  std::ofstream f(path);
  f.precision(17);
  f << "name = \"scaled\"\ndensity_kg_m3 = 2700.0\nkn_over_ks = 2.5\nfriction = 0.5\n"
    << "bond = \"contact\"\nkn_N_per_m = " << 8.0e10 * k_scale
    << "\ntn_mean_N = " << 6.0e4 * s_scale << "\ntn_std_N = " << 1.5e4 * s_scale
    << "\nts_mean_N = " << 1.2e5 * s_scale << "\nts_std_N = " << 3.0e4 * s_scale
    << "\n[specimen]\nrmin_mm = 0.4\nrmax_mm = 0.6\nporosity = 0.16\n"
    << "[calibration]\nucs_MPa = " << 150.0 * s_scale << "\ntensile_MPa = " << 20.0 * s_scale
    << "\n";
  return path;
}

nlohmann::json run_cut(const std::string& out, const std::string& material, double speed) {
  const std::string data = ROCKCUT_TEST_DATA;
  fs::remove_all(out);
  std::ostringstream cmd;
  cmd.precision(17);
  cmd << ROCKCUT_BINARY << " run " << data << "/../../scenes/cut.toml --out " << out
      << " --quiet --threads 2 --set material=" << material << " --set pick.speed_m_s=" << speed
      << " --set block.width_mm=30 --set block.height_mm=20 --set pick.cut_depth_mm=8"
      << " --set cut.stop_penetration_mm=0.6 --set output.movie_every_mm=0 --set "
         "output.results_h5=false"
      << " --set output.maps_at_mm=[] --set output.image_width_px=160 --set "
         "output.image_height_px=100";
  EXPECT_EQ(std::system(cmd.str().c_str()), 0) << cmd.str();
  return nlohmann::json::parse(std::ifstream(out + "/summary.json"));
}

// The crack log without its time column (time scales by 1/sqrt(lambda)) and energy
// column (scales by lambda): step, place, orientation, length, type, discs, penetration.
std::vector<std::string> crack_rows(const std::string& out) {
  std::ifstream in(out + "/cracks.csv");
  std::vector<std::string> rows;
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, ',')) cells.push_back(c);
    if (cells.size() < 11) continue;
    rows.push_back(cells[0] + "," + cells[2] + "," + cells[3] + "," + cells[4] + "," + cells[5] +
                   "," + cells[6] + "," + cells[7] + "," + cells[8] + "," + cells[10]);
  }
  return rows;
}

}  // namespace

TEST(CutSimilarity, StiffnessAndStrengthsScaledTogetherGiveTheSameCut) {
  const fs::path tmp =
      fs::temp_directory_path() / ("rockcut_similarity_" + std::to_string(getpid()));
  fs::create_directories(tmp);
  const auto base =
      run_cut((tmp / "base").string(), write_material((tmp / "base.toml").string(), 1, 1), 0.5);
  const auto soft = run_cut((tmp / "soft").string(),
                            write_material((tmp / "soft.toml").string(), 0.25, 0.25), 0.25);
  const auto rows_base = crack_rows((tmp / "base").string());
  ASSERT_GT(rows_base.size(),
            10u);  // a cut that breaks bonds, so that the comparison means something
  EXPECT_EQ(rows_base, crack_rows((tmp / "soft").string()));
  EXPECT_EQ(base["cracks"], soft["cracks"]);
  EXPECT_EQ(base["steps"], soft["steps"]);
  EXPECT_EQ(base["peak_cutting_force_N"].get<double>(),
            4.0 * soft["peak_cutting_force_N"].get<double>());
  EXPECT_EQ(base["mean_cutting_force_N"].get<double>(),
            4.0 * soft["mean_cutting_force_N"].get<double>());
  EXPECT_EQ(base["outlined_chip_length_mm"], soft["outlined_chip_length_mm"]);
  EXPECT_EQ(base["crushed_area_mm2"], soft["crushed_area_mm2"]);
  // The summary's dimensionless numbers are those of the rock, not of its scale.
  EXPECT_EQ(base["material"]["tn_over_kn_um"], soft["material"]["tn_over_kn_um"]);
  EXPECT_EQ(base["material"]["ts_over_tn"], soft["material"]["ts_over_tn"]);
  EXPECT_DOUBLE_EQ(base["material"]["tn_over_kn_um"].get<double>(), 6.0e4 / 8.0e10 * 1e6);
  const double pe = base["analytical"]["peak_over_evans_per_m"].get<double>();
  EXPECT_DOUBLE_EQ(pe, base["peak_cutting_force_N"].get<double>() /
                           base["analytical"]["evans_N_per_m"].get<double>());
  EXPECT_NEAR(pe, soft["analytical"]["peak_over_evans_per_m"].get<double>(), 1e-12 * pe);
}

TEST(CutSimilarity, ScalingTheStiffnessAloneChangesTheCut) {
  // The control: a softer rock of the same strengths is a different rock (4 times the
  // strain to break a bond), so its crack log must differ from the base cut's.
  const fs::path tmp =
      fs::temp_directory_path() / ("rockcut_similarity_control_" + std::to_string(getpid()));
  fs::create_directories(tmp);
  run_cut((tmp / "base").string(), write_material((tmp / "base.toml").string(), 1, 1), 0.5);
  run_cut((tmp / "soft").string(), write_material((tmp / "soft.toml").string(), 0.25, 1), 0.25);
  EXPECT_NE(crack_rows((tmp / "base").string()), crack_rows((tmp / "soft").string()));
}
