// A study stopped by SIGTERM: it exits 128 + 15, says what finished, writes no table of a
// part of its seeds (and removes an earlier one), and the same command then finishes it.
// The corner-radius and long-cut studies (rock-strength shares the former's code) and
// `rockcut accuracy`.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace fs = std::filesystem;

namespace {

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// `rockcut ARGS... --jobs 1 --out OUT` as a child, its stderr to `err`.
pid_t run(std::vector<std::string> args, const std::string& out, const std::string& err) {
  args.insert(args.begin(), ROCKCUT_BINARY);
  args.insert(args.end(), {"--jobs", "1", "--out", out});
  const pid_t pid = fork();
  if (pid == 0) {
    if (!freopen("/dev/null", "w", stdout) || !freopen(err.c_str(), "w", stderr)) _exit(126);
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(ROCKCUT_BINARY, argv.data());
    _exit(127);
  }
  return pid;
}

// The quick corner-radius study at one seed: four ~2 s cuts.
const std::vector<std::string> kQuickStudy = {"study", "corner-radius", "--quick", "--seeds", "1"};

void wait_for(const std::string& path) {
  const auto t0 = std::chrono::steady_clock::now();
  while (!std::filesystem::exists(path) &&
         std::chrono::steady_clock::now() - t0 < std::chrono::seconds(60))
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
}

int wait_exit(pid_t pid) {
  int st = 0;
  waitpid(pid, &st, 0);
  return WIFEXITED(st) ? WEXITSTATUS(st) : 1000 + WTERMSIG(st);
}

// A fresh folder for test `name`, with OUT = dir/out in it; returns OUT.
std::string fresh_out(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("rockcut_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "out");
  return (dir / "out").string();
}

// Runs `rockcut ARGS...` into out, sends SIGTERM once `first` exists (its first finished
// run), and returns the exit status; stderr goes to out + ".stderr".
int stopped_after(const std::vector<std::string>& args, const std::string& out,
                  const std::string& first) {
  const pid_t pid = run(args, out, out + ".stderr");
  if (pid <= 0) return -1;
  wait_for(first);
  kill(pid, SIGTERM);
  return wait_exit(pid);
}

}  // namespace

TEST(StudyStop, WritesNoPartialTableAndTheSameCommandFinishesIt) {
  const std::string out = fresh_out("study_stop"), err = out + ".stderr";
  // An earlier run's table and figure, which the stopped study must not leave behind.
  std::ofstream(out + "/table.md") << "Ensemble of 9 seed(s) per case\n";
  std::ofstream(out + "/fig10_corner_radius.png") << "old";

  const std::string first = out + "/runs/r0-s1/summary.json";
  EXPECT_EQ(stopped_after(kQuickStudy, out, first), 128 + SIGTERM) << read(err);
  ASSERT_TRUE(fs::exists(first)) << read(err);
  for (const char* f : {"table.md", "table.json", "table.csv", "fig10_corner_radius.png"})
    EXPECT_FALSE(fs::exists(out + "/" + f)) << f;
  const std::string said = read(err);
  EXPECT_NE(said.find("stopped by signal 15"), std::string::npos) << said;
  EXPECT_NE(said.find("No table was written"), std::string::npos) << said;
  EXPECT_NE(read(out + "/runs/sweep.csv").find("r0-s1,done"), std::string::npos);

  // The same command skips the finished run and writes the whole table.
  const auto before = fs::last_write_time(first);
  const pid_t again = run(kQuickStudy, out, err);
  ASSERT_GT(again, 0);
  EXPECT_EQ(wait_exit(again), 0) << read(err);
  EXPECT_EQ(fs::last_write_time(first), before);
  const std::string table = read(out + "/table.md");
  EXPECT_EQ(table.rfind("Ensemble of 1 seed(s) per case", 0), 0u) << table;
  EXPECT_EQ(table.find("left out"), std::string::npos) << table;
  fs::remove_all(fs::path(out).parent_path());
}

// The long-cut study likewise: no long_cut.md of the seeds that finished, and an earlier one
// removed.
TEST(StudyStop, LongCutWritesNoPartialTable) {
  const std::string out = fresh_out("lc_stop"), err = out + ".stderr";
  std::ofstream(out + "/long_cut.md") << "# Long cut over seeds\n\n9 of 9 seeds finished.\n";
  // Short cuts of a small block (~1.5 s each), three seeds.
  const std::vector<std::string> args = {"study",   "long-cut",
                                         "--seeds", "3",
                                         "--set",   "block.width_mm=30",
                                         "--set",   "block.height_mm=14",
                                         "--set",   "pick.cut_depth_mm=6",
                                         "--set",   "cut.stop_travel_mm=3",
                                         "--set",   "output.maps_at_mm=[]"};
  EXPECT_EQ(stopped_after(args, out, out + "/runs/s1/summary.json"), 128 + SIGTERM) << read(err);
  EXPECT_FALSE(fs::exists(out + "/long_cut.md"));
  EXPECT_FALSE(fs::exists(out + "/long_cut.json"));
  EXPECT_NE(read(err).find("No table was written"), std::string::npos) << read(err);
  fs::remove_all(fs::path(out).parent_path());
}

// `rockcut accuracy` likewise: no accuracy.md of the runs that finished, and an earlier
// one removed.
TEST(StudyStop, AccuracyWritesNoPartialTable) {
  const std::string out = fresh_out("acc_stop"), err = out + ".stderr";
  std::ofstream(out + "/accuracy.md") << "an earlier table\n";
  const std::string root = ROCKCUT_SOURCE_DIR;
  const std::vector<std::string> args = {
      "accuracy", "--quick",  "--seeds",        "2",          "--group",
      "cut dt",   "--scenes", root + "/scenes", "--material", root + "/materials/rock5.toml"};
  EXPECT_EQ(stopped_after(args, out, out + "/case0/accuracy_run.json"), 128 + SIGTERM) << read(err);
  for (const char* f : {"accuracy.md", "accuracy.csv", "accuracy_seeds.csv", "accuracy.png"})
    EXPECT_FALSE(fs::exists(out + "/" + f)) << f;
  EXPECT_NE(read(err).find("No table was written"), std::string::npos) << read(err);
  fs::remove_all(fs::path(out).parent_path());
}
