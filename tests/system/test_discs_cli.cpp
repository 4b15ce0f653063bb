// rockcut: the general scene from the command line: the shipped scene files run, a killed
// run resumes bit for bit, and a bad scene is refused with its file, key and value.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

namespace fs = std::filesystem;

namespace {

const std::string kBin = ROCKCUT_BINARY;
const std::string kRoot = std::string(ROCKCUT_TEST_DATA) + "/../..";

std::string slurp(const std::string& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string fresh(const std::string& name) {
  const std::string d = (fs::temp_directory_path() / ("rockcut_discs_cli_" + name)).string();
  fs::remove_all(d);
  return d;
}

int run(const std::string& args) { return WEXITSTATUS(std::system((kBin + " " + args).c_str())); }

// A run long enough to kill mid-way: 400 undamped discs, checkpoints every 2000 steps.
std::vector<std::string> long_run(const std::string& out) {
  return {kBin,
          "run",
          kRoot + "/verification/energy-dt/scene.toml",
          "--out",
          out,
          "--quiet",
          "--threads",
          "1",
          "--set",
          "run.steps=30000",
          "--set",
          "output.checkpoint_every=2000",
          "--set",
          "output.checkpoint_every_s=0",
          "--set",
          "output.trajectory_ids=[5, 200]",
          "--set",
          "output.trajectory_every=100",
          "--set",
          "output.state_every=5000",
          "--set",
          "output.energy=true"};
}

std::string joined(const std::vector<std::string>& a) {
  std::string s;
  for (const auto& x : a) s += "'" + x + "' ";
  return s;
}

}  // namespace

TEST(DiscsCli, ShippedScenesRun) {
  for (const char* s : {"collision", "incline", "oblique"}) {
    const std::string out = fresh(s);
    ASSERT_EQ(run("run " + kRoot + "/scenes/" + s + ".toml --out " + out + " --quiet"), 0) << s;
    for (const char* f : {"summary.json", "history.csv", "trajectory.csv", "results.h5"})
      EXPECT_TRUE(fs::exists(out + "/" + f)) << s << " " << f;
    EXPECT_EQ(fs::exists(out + "/walls.csv"), std::string(s) == "incline") << s;
  }
}

TEST(DiscsCli, KillAndResumeIsBitIdentical) {
  const std::string ref = fresh("reference"), dir = fresh("killed");
  ASSERT_EQ(std::system(joined(long_run(ref)).c_str()), 0);
  const std::vector<std::string> args = long_run(dir);
  const pid_t pid = fork();
  if (pid == 0) {
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    _exit(127);
  }
  // Kill once the second checkpoint is there (the first has stepped back to .prev).
  const auto t0 = std::chrono::steady_clock::now();
  bool reached = false;
  while (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() < 60) {
    if (fs::exists(dir + "/checkpoint.prev.bin")) {
      reached = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  kill(pid, SIGKILL);
  int st = 0;
  waitpid(pid, &st, 0);
  ASSERT_TRUE(reached) << "no second checkpoint within 60 s";
  ASSERT_FALSE(fs::exists(dir + "/summary.json")) << "the run finished before the kill";
  ASSERT_EQ(std::system((joined(args) + " --resume").c_str()), 0);
  const nlohmann::json a = nlohmann::json::parse(slurp(ref + "/summary.json"));
  const nlohmann::json b = nlohmann::json::parse(slurp(dir + "/summary.json"));
  EXPECT_TRUE(b.at("resumed").get<bool>());
  EXPECT_EQ(a.at("state_hash"), b.at("state_hash"));
  EXPECT_EQ(a.at("energy").at("balance_error_J"), b.at("energy").at("balance_error_J"));
  EXPECT_EQ(a.at("states_in_results_h5"), b.at("states_in_results_h5"));
  for (const char* f : {"history.csv", "trajectory.csv", "walls.csv"})
    EXPECT_EQ(slurp(ref + "/" + f), slurp(dir + "/" + f)) << f;
}

TEST(DiscsCli, BadSceneIsRefusedWithFileKeyAndValue) {
  const std::string out = fresh("bad");
  const std::string scene = out + ".toml";
  std::ofstream(scene) << "scene = \"discs\"\nrun.steps = 10\n"
                          "disc = [{ x_mm = 0, y_mm = 0, r_mm = -1 }]\n"
                          "[[material]]\nname = \"m\"\n";
  const std::string log = out + ".log";
  EXPECT_EQ(run("run " + scene + " --out " + out + " 2> " + log), 2);
  const std::string msg = slurp(log);
  for (const char* p : {"bad.toml", "disc[1].r_mm", "-1"})
    EXPECT_NE(msg.find(p), std::string::npos) << p << " not in " << msg;
  EXPECT_FALSE(fs::exists(out + "/summary.json"));
}
