// Tests of rockcut sweep as child processes: failed rows, skipping finished rows, resuming
// after SIGTERM, the combined CSV and the GNU parallel job list.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "drivers/scene.hpp"
#include "studies/sweep_run.hpp"

namespace fs = std::filesystem;
using namespace rockcut;

namespace {

std::string tmpdir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() /
                     ("rockcut_test_sweeprun_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p.string();
}

void write(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

const char* kMaterial =
    "name = \"prov5\"\ndensity_kg_m3 = 2700.0\nkn_N_per_m = 8.0e10\nkn_over_ks = 2.5\nfriction = "
    "0.5\n"
    "bond = \"contact\"\ntn_mean_N = 6.0e4\ntn_std_N = 1.5e4\nts_mean_N = 1.2e5\nts_std_N = 3.0e4\n"
    "[specimen]\nrmin_mm = 0.4\nrmax_mm = 0.6\nporosity = 0.16\n";

// Box scene small enough for ~0.1 s a row.
std::string box_scene(const std::string& dir) {
  const std::string p = dir + "/box.toml";
  write(p,
        "scene = \"box\"\n[box]\nwidth_mm = 6.0\nheight_mm = 6.0\nsteps = 200\nrelax_steps = 50\n"
        "top_speed_m_s = 0.5\n");
  return p;
}

// Eight rows: six box rows, one cut that fails in its child (a cut depth the block cannot
// hold: valid for the schema, refused by the scene; values the schema refuses stop the
// whole sweep before it starts, tests/system/test_bad_input.cpp), one tiny cut.
std::string eight_row_table(const std::string& dir) {
  write(dir + "/prov5.toml", kMaterial);
  write(dir + "/cut.toml", "scene = \"cut\"\nmaterial = \"" + dir + "/prov5.toml\"\n");
  std::string t =
      "scene,name,seed,box.steps,block.width_mm,block.height_mm,pick.cut_depth_mm,"
      "cut.stop_penetration_mm,output.movie_every_mm,output.results_h5\n";
  for (int k = 1; k <= 6; ++k)
    t += "box.toml,b" + std::to_string(k) + "," + std::to_string(k) + ",200,,,,,,\n";
  t += "cut.toml,bad,7,,12,8,9,0.2,0,false\n";
  t += "cut.toml,cut,1,,12,8,3,0.2,0,false\n";
  write(dir + "/table.csv", t);
  box_scene(dir);
  return dir + "/table.csv";
}

SweepOptions options(const std::string& out) {
  SweepOptions o;
  o.out_dir = out;
  o.jobs = 2;
  o.binary = ROCKCUT_BINARY;
  o.progress = false;
  return o;
}

fs::file_time_type mtime(const std::string& p) { return fs::last_write_time(p); }

}  // namespace

// Runs, survives the bad row, writes the CSV, skips finished rows, re-runs a changed one.
TEST(Sweep, RunsSkipsAndRerunsChangedRows) {
  register_builtin_scenes();
  const std::string dir = tmpdir("run");
  const SweepTable t = read_sweep_table(eight_row_table(dir));
  const SweepOptions o = options(dir + "/out");
  SweepResult r = run_sweep(t, o);
  EXPECT_EQ(r.done, 7);
  EXPECT_EQ(r.failed, 1);
  EXPECT_EQ(r.rows[6].status, RowStatus::kFailed);
  EXPECT_EQ(r.rows[6].exit_code, 2);
  const std::string err = read(dir + "/out/bad/error.log");
  EXPECT_NE(err.find("pick.cut_depth_mm"), std::string::npos) << err;
  EXPECT_NE(err.find("exit code: 2"), std::string::npos) << err;
  EXPECT_TRUE(fs::exists(dir + "/out/cut/summary.json"));

  const std::string csv = read(write_sweep_csv(t, o));
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 9);
  EXPECT_NE(csv.find("cracks.tensile"), std::string::npos);
  EXPECT_NE(csv.find("\nbad,failed,"), std::string::npos);
  EXPECT_NE(csv.find("\ncut,done,"), std::string::npos);

  const auto before = mtime(dir + "/out/b1/summary.json");
  r = run_sweep(t, o);
  EXPECT_EQ(r.skipped, 7);
  EXPECT_EQ(r.done, 0);
  EXPECT_EQ(r.failed, 1);
  EXPECT_EQ(mtime(dir + "/out/b1/summary.json"), before);

  // A changed row (different box.steps) is run again; the others are not.
  SweepTable t2 = t;
  ASSERT_EQ(t2.rows[1].sets[1].first, "box.steps");
  t2.rows[1].sets[1].second = "150";
  r = run_sweep(t2, o);
  EXPECT_EQ(r.done, 1);
  EXPECT_EQ(r.rows[1].status, RowStatus::kDone);
  EXPECT_EQ(r.skipped, 6);
}

// SIGTERM to `rockcut sweep` mid-way: the re-run skips the rows that finished.
TEST(Sweep, ResumesAfterSigterm) {
  const std::string dir = tmpdir("sig");
  box_scene(dir);
  std::string t = "scene,seed,box.steps,box.width_mm\n";
  for (int k = 1; k <= 8; ++k) t += "box.toml," + std::to_string(k) + ",6000,12\n";
  write(dir + "/table.csv", t);
  const std::string out = dir + "/out";
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const int devnull = open("/dev/null", 1);
    dup2(devnull, 1);
    dup2(devnull, 2);
    execl(ROCKCUT_BINARY, ROCKCUT_BINARY, "sweep", (dir + "/table.csv").c_str(), "--out",
          out.c_str(), "--jobs", "1", static_cast<char*>(nullptr));
    _exit(127);
  }
  // Wait for the second row to finish, then stop the sweep.
  const auto t0 = std::chrono::steady_clock::now();
  while (!fs::exists(out + "/row-001/summary.json") &&
         std::chrono::steady_clock::now() - t0 < std::chrono::seconds(20))
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  kill(pid, SIGTERM);
  int st = 0;
  waitpid(pid, &st, 0);
  ASSERT_TRUE(WIFEXITED(st));
  EXPECT_EQ(WEXITSTATUS(st), 128 + SIGTERM);
  int finished = 0;
  for (int k = 0; k < 8; ++k)
    finished += fs::exists(out + "/row-00" + std::to_string(k) + "/summary.json");
  ASSERT_GE(finished, 2);
  ASSERT_LT(finished, 8) << "the sweep finished before the signal; make the rows longer";

  register_builtin_scenes();
  const SweepTable table = read_sweep_table(dir + "/table.csv");
  SweepOptions o = options(out);
  const auto before = mtime(out + "/row-000/summary.json");
  const SweepResult r = run_sweep(table, o);
  EXPECT_EQ(r.skipped, finished);
  EXPECT_EQ(r.done, 8 - finished);
  EXPECT_EQ(r.failed, 0);
  EXPECT_EQ(mtime(out + "/row-000/summary.json"), before);
}

// The emitted job list runs under GNU parallel and combine.sh builds the same CSV.
TEST(Sweep, EmittedJobsRunWithGnuParallel) {
  register_builtin_scenes();
  const std::string dir = tmpdir("emit");
  const SweepTable t = read_sweep_table(eight_row_table(dir));
  const SweepOptions o = options(dir + "/out");
  const auto files = emit_sweep_scripts(t, o, dir + "/table.csv", true);
  ASSERT_EQ(files.size(), 3u);
  const std::string jobs = read(dir + "/out/jobs.txt");
  EXPECT_EQ(std::count(jobs.begin(), jobs.end(), '\n'), 8);
  const std::string slurm = read(dir + "/out/sweep.slurm");
  EXPECT_NE(slurm.find("#SBATCH --array=0-7"), std::string::npos);
  if (std::system("command -v parallel > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "GNU parallel not installed";
  const std::string cmd = "parallel --will-cite -j 2 < " + dir + "/out/jobs.txt > /dev/null 2>&1";
  const int rc = std::system(cmd.c_str());
  EXPECT_NE(rc, 0);  // the bad row fails
  ASSERT_EQ(std::system((dir + "/out/combine.sh > /dev/null").c_str()), 0);
  const std::string csv = read(dir + "/out/sweep.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 9);
  EXPECT_NE(csv.find("\nb3,done,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("\ncut,done,"), std::string::npos) << csv;
  EXPECT_EQ(csv.find("\nbad,done,"), std::string::npos);
}
