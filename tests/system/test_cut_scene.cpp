// The cut scene end to end on a small block: every summary key the issue names is
// present, and the counts agree with the crack log and the history.
#include <gtest/gtest.h>
#include <sched.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "analysis/fragments.hpp"
#include "io/results_h5.hpp"

namespace fs = std::filesystem;

namespace {

std::string run_small_cut(const std::string& out, const std::string& extra, int threads = 2) {
  const std::string data = ROCKCUT_TEST_DATA;
  fs::remove_all(out);
  const std::string cmd =
      std::string(ROCKCUT_BINARY) + " run " + data + "/../../scenes/cut.toml --out " + out +
      " --quiet --threads " + std::to_string(threads) + " --set material=" + data + "/prov5.toml" +
      " --set block.width_mm=30 --set block.height_mm=20 --set pick.cut_depth_mm=8" +
      " --set cut.stop_penetration_mm=0.6 --set output.movie_every_mm=0" +
      " --set output.image_width_px=320 --set output.image_height_px=200" +
      " --set output.maps_at_mm=[0.3,0.6] " + extra;
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
  return out;
}

size_t lines_of(const std::string& path) {
  std::ifstream in(path);
  size_t n = 0;
  std::string line;
  while (std::getline(in, line)) ++n;
  return n;
}

}  // namespace

TEST(CutScene, SummaryKeysPresentAndConsistent) {
  const std::string out = run_small_cut(
      fs::temp_directory_path() / ("rockcut_cut_scene_" + std::to_string(getpid())), "");
  std::ifstream in(out + "/summary.json");
  const nlohmann::json s = nlohmann::json::parse(in);
  for (const char* k : {"peak_cutting_force_N", "mean_cutting_force_N", "fragments",
                        "main_chip_length_mm", "crushed_area_mm2", "radial_cracks", "cut_area_mm2",
                        "thickness_m", "analytical", "specific_energy", "provenance", "seed",
                        "scene", "outlined_chip_length_mm", "outlined_chip", "settle", "stages"})
    EXPECT_TRUE(s.contains(k)) << k;
  EXPECT_EQ(s["outlined_chip_length_mm"].get<double>(),
            s["outlined_chip"]["length_mm"].get<double>());
  for (const char* k : {"crack_proxy_per_mm2", "work_MJ_per_m3", "force_over_section_MJ_per_m3"})
    EXPECT_TRUE(s["specific_energy"].contains(k)) << k;
  const int tensile = s["cracks"]["tensile"], shear = s["cracks"]["shear"];
  EXPECT_GT(tensile + shear, 0);
  // Crack counts equal the crack log's length (cracks.csv has a header line).
  EXPECT_EQ(lines_of(out + "/cracks.csv"), size_t(tensile + shear) + 1);
  // The force rises above zero and the history reaches the stop penetration.
  EXPECT_GT(s["peak_cutting_force_N"].get<double>(), 0.0);
  EXPECT_GE(s["penetration_mm"].get<double>(), 0.6);
  EXPECT_TRUE(fs::exists(out + "/crackmap_0.30mm.png"));
  EXPECT_TRUE(fs::exists(out + "/force.png"));
  EXPECT_FALSE(s["provenance"]["git_hash"].get<std::string>().empty());
  EXPECT_EQ(s["cracks"]["total"].get<int>(), tensile + shear);
  // The linear-cut observables are the history's and the fragments': every peak is a row
  // of the force curve, so none exceeds its largest, and every chip is a fragment.
  ASSERT_TRUE(s.contains("long_cut"));
  const nlohmann::json& lc = s["long_cut"];
  EXPECT_EQ(lc["mean_force_N"].get<double>(), s["mean_cutting_force_N"].get<double>());
  ASSERT_EQ(lc["peak_force_N"].size(), lc["peaks"].get<size_t>());
  for (const auto& f : lc["peak_force_N"])
    EXPECT_LE(f.get<double>(), s["peak_cutting_force_N"].get<double>());
  EXPECT_LE(lc["chips"].get<size_t>(), s["fragments"].size());
  for (const auto& a : lc["chip_area_mm2"])
    EXPECT_GE(a.get<double>(), lc["chip_min_area_mm2"].get<double>());
}

// The summary names both peaks (the largest 0.01 mm average, the force curve's, and the
// largest single step's), and its work is history.csv's: they were 0.1 % apart (a trapezoid
// over the averages against the step sum).
TEST(CutScene, PeaksAreNamedAndTheWorkIsTheHistorys) {
  const std::string out = run_small_cut(fs::temp_directory_path() / "rockcut_cut_peaks", "");
  std::ifstream in(out + "/summary.json");
  const nlohmann::json s = nlohmann::json::parse(in);
  ASSERT_TRUE(s.contains("peak_cutting_force_per_step_N"));
  const double avg = s["peak_cutting_force_N"], step = s["peak_cutting_force_per_step_N"];
  EXPECT_GT(step, avg);  // a mean over many steps is below their largest
  EXPECT_LT(step, 1.5 * avg);
  ASSERT_TRUE(s.contains("peak_definitions"));
  EXPECT_TRUE(s["peak_definitions"].contains("peak_cutting_force_N"));
  EXPECT_TRUE(s["peak_definitions"].contains("peak_cutting_force_per_step_N"));
  std::ifstream h(out + "/history.csv");
  std::string line, last;
  std::getline(h, line);
  // The column of work_J (the energy budget's columns follow it).
  const size_t col = size_t(std::count(line.begin(), line.begin() + line.find("work_J"), ','));
  ASSERT_NE(line.find(",work_J,"), std::string::npos) << line;
  while (std::getline(h, line)) last = line;
  std::stringstream row(last);
  std::string field;
  for (size_t c = 0; c <= col; ++c) std::getline(row, field, ',');
  const double work = std::stod(field);
  EXPECT_NEAR(s["work_J"].get<double>(), work, 1e-9 * work);  // history.csv has 10 digits
  EXPECT_NEAR(std::stod(last), s["penetration_mm"].get<double>(), 1e-9);  // a row at the end
  // scenes/cut.toml keeps the energy budget: the walls' work is the pick's (the supports do
  // not move), and the budget closes to under 1 % of it.
  ASSERT_TRUE(s.contains("energy"));
  const nlohmann::json& e = s["energy"];
  EXPECT_NEAR(e["boundary_work_J"].get<double>(), s["work_J"].get<double>(), 1e-9 * work);
  EXPECT_LT(std::fabs(e["balance_error_over_boundary_work"].get<double>()), 0.01);
  EXPECT_GT(e["bond_break_J"].get<double>(), 0.0);
  EXPECT_GT(e["slip_J"].get<double>(), 0.0);
  EXPECT_GT(e["local_damping_J"].get<double>(), 0.0);
}

TEST(CutScene, SameSeedSameResultOnOneAndTwoThreads) {
  const std::string a =
      run_small_cut(fs::temp_directory_path() / ("rockcut_cut_t2_" + std::to_string(getpid())),
                    "--set output.results_h5=false");
  const std::string b =
      run_small_cut(fs::temp_directory_path() / ("rockcut_cut_t1_" + std::to_string(getpid())),
                    "--set output.results_h5=false", 1);
  nlohmann::json sa = nlohmann::json::parse(std::ifstream(a + "/summary.json"));
  nlohmann::json sb = nlohmann::json::parse(std::ifstream(b + "/summary.json"));
  EXPECT_EQ(sa["state_hash"], sb["state_hash"]);
  EXPECT_EQ(sa["cracks"], sb["cracks"]);
  EXPECT_EQ(sa["peak_cutting_force_N"], sb["peak_cutting_force_N"]);
}

namespace {

std::vector<std::vector<double>> read_csv_rows(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::vector<double>> rows;
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::vector<double> r;
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, ',')) r.push_back(std::stod(c));
    rows.push_back(r);
  }
  return rows;
}

}  // namespace

TEST(CutScene, EachChipIsStampedWithTheCheckThatFoundItOff) {
  // Results frames at every fragment check: the main chip's discs must sit on the rock
  // body in the frame before its detached_at_mm and all off it from that frame on.
  std::string maps = "[";
  for (int k = 1; k <= 30; ++k) maps += (k > 1 ? "," : "") + std::to_string(0.05 * k);
  const std::string out =
      run_small_cut(fs::temp_directory_path() / ("rockcut_cut_chips_" + std::to_string(getpid())),
                    "--set cut.stop_penetration_mm=1.5 --set output.image_width_px=128"
                    " --set output.image_height_px=80 --set output.maps_at_mm=" +
                        maps + "]");
  const nlohmann::json s = nlohmann::json::parse(std::ifstream(out + "/summary.json"));
  ASSERT_FALSE(s["fragments"].empty()) << "the small cut must cut off a chip by 1.5 mm";
  const double pen = s["penetration_mm"].get<double>();
  for (const auto& f : s["fragments"]) {
    EXPECT_GE(f["detached_at_mm"].get<double>(), 0.0);
    EXPECT_LE(f["detached_at_mm"].get<double>(), pen);
  }
  const double when = s["main_chip_detached_at_mm"].get<double>();
  EXPECT_EQ(when, s["fragments"][0]["detached_at_mm"].get<double>());
  const auto rows = read_csv_rows(out + "/chip_history.csv");
  ASSERT_GE(rows.size(), 30u);
  EXPECT_EQ(rows.back()[2], double(s["fragments"].size()));  // the last check is the final state
  // The stage samples are the last columns: the summary's stage times are the first rows
  // at which each held.
  ASSERT_EQ(rows.back().size(), 12u);
  const nlohmann::json& st = s["stages"];
  EXPECT_NEAR(rows.back()[10], st["surface_chip_length_mm_at_end"].get<double>(),
              1e-6);  // CSV digits
  double p2 = -1, p3 = -1;
  for (const auto& r : rows) {
    if (p2 < 0 && r[7] > 0 && r[9] >= 1) p2 = r[0];
    if (p3 < 0 && r[10] > 0) p3 = r[0];
  }
  EXPECT_EQ(st["zone_with_radial_crack_mm"].is_null(), p2 < 0);
  EXPECT_EQ(st["main_crack_to_surface_mm"].is_null(), p3 < 0);
  if (p2 >= 0) {
    EXPECT_NEAR(st["zone_with_radial_crack_mm"].get<double>(), p2, 1e-6);
  }
  if (p3 >= 0) {
    EXPECT_NEAR(st["main_crack_to_surface_mm"].get<double>(), p3, 1e-6);
  }

  rockcut::ResultsReader r(out + "/results.h5");
  ASSERT_GE(r.frames(), 30u);
  const rockcut::ResultsFrame last = r.frame(r.frames() - 1);
  std::vector<size_t> chip;
  for (size_t i = 0; i < last.fragment_id.size(); ++i)
    if (last.fragment_id[i] == 1) chip.push_back(i);
  ASSERT_EQ(chip.size(), s["fragments"][0]["discs"].get<size_t>());
  int first_off = -1;
  for (size_t k = 0; k < r.frames() && first_off < 0; ++k) {
    const rockcut::ResultsFrame f = r.frame(k);
    bool off = true;
    for (size_t i : chip) off = off && f.fragment_id[i] != rockcut::kRockBody;
    if (off) first_off = int(k);
  }
  ASSERT_GE(first_off, 1) << "the chip is on the body in the first frame";
  const rockcut::ResultsFrame before = r.frame(first_off - 1), at = r.frame(first_off);
  for (size_t i : chip) EXPECT_EQ(before.fragment_id[i], rockcut::kRockBody);
  double at_pen = -1;
  for (const auto& row : rows)
    if (row[1] == double(at.step)) at_pen = row[0];
  EXPECT_NEAR(at_pen, when, 1e-6) << "frame step " << at.step;  // the CSV keeps 10 digits
}

namespace {

int allowed_cpus() {
  cpu_set_t set;
  CPU_ZERO(&set);
  return sched_getaffinity(0, sizeof set, &set) == 0 ? CPU_COUNT(&set) : 1;
}

// The small cut with a movie of six frames, with no --threads; env is prefixed.
nlohmann::json movie_cut(const std::string& name, const std::string& env) {
  const std::string data = ROCKCUT_TEST_DATA;
  const std::string out = fs::temp_directory_path() / (name + std::to_string(getpid()));
  fs::remove_all(out);
  const std::string cmd =
      "env -u OMP_NUM_THREADS " + env + " " + std::string(ROCKCUT_BINARY) + " run " + data +
      "/../../scenes/cut.toml --out " + out + " --quiet --set material=" + data + "/prov5.toml" +
      " --set block.width_mm=30 --set block.height_mm=20 --set pick.cut_depth_mm=8" +
      " --set cut.stop_penetration_mm=0.6 --set output.movie_every_mm=0.1" +
      " --set output.image_width_px=320 --set output.image_height_px=200" +
      " --set output.maps_at_mm=[0.6] --set output.results_h5=false";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
  return nlohmann::json::parse(std::ifstream(out + "/summary.json"));
}

}  // namespace

// A movie's picture worker needs a core of its own: with no thread count given, a run that
// draws one steps on one thread fewer than the CPUs it may use; OMP_NUM_THREADS still rules.
TEST(CutScene, AMovieRunLeavesACoreToThePictures) {
  const int cpus = allowed_cpus();
  if (cpus < 2) GTEST_SKIP() << "one CPU: nothing to leave";
  EXPECT_EQ(movie_cut("rockcut_cut_movie_", "")["threads"].get<int>(), cpus - 1);
  EXPECT_EQ(movie_cut("rockcut_cut_movie_omp_", "OMP_NUM_THREADS=2")["threads"].get<int>(), 2);
}
