// rockcut: the command line's I/O promises, tested on the built binary: a run killed
// mid-way and resumed ends bit-identical to an uninterrupted one; SIGTERM leaves complete
// outputs; damaged files are refused by info and render; render draws every mode;
// the documented h5py snippet reads a cut's results; docs/user/scene-keys.md is current.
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

#include "io/checkpoint.hpp"
#include "render/image.hpp"
#include "tests/support/files.hpp"

namespace fs = std::filesystem;

namespace {

const std::string kBin = ROCKCUT_BINARY;
const std::string kData = ROCKCUT_TEST_DATA;
const std::string kRoot = kData + "/../..";

// The small, fast cut of these tests (about 17k steps, 600 discs, a few seconds),
// with HDF5 frames at five penetrations and a checkpoint every 1500 steps.
std::vector<std::string> cut_args(const std::string& out) {
  std::vector<std::string> a = {
      kBin, "run", kRoot + "/scenes/cut.toml", "--out", out, "--threads", "1", "--quiet"};
  for (const char* s : {"block.width_mm=30", "block.height_mm=20", "pick.cut_depth_mm=8",
                        "cut.stop_penetration_mm=0.5", "output.movie_every_mm=0",
                        "output.maps_at_mm=[0.1, 0.2, 0.3, 0.4, 0.5]", "output.image_width_px=320",
                        "output.image_height_px=200", "output.checkpoint_every=1500",
                        "output.checkpoint_every_s=0"}) {
    a.push_back("--set");
    a.push_back(s);
  }
  a.push_back("--set");
  a.push_back("material=" + kData + "/prov5.toml");
  return a;
}

std::string quoted(const std::vector<std::string>& args) {
  std::string s;
  for (const auto& a : args) s += "'" + a + "' ";
  return s;
}

struct Result {
  int rc = -1;
  std::string out, err;
};

using rockcut::fixture::slurp;

// Runs a command line through the shell; stdout and stderr captured apart.
Result sh(const std::string& cmd, const std::string& tag) {
  const std::string o =
      ::testing::TempDir() + "rockcut_cli_" + std::to_string(getpid()) + "_" + tag;
  const int st = std::system((cmd + " >'" + o + ".out' 2>'" + o + ".err'").c_str());
  Result r;
  r.rc = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
  r.out = slurp(o + ".out");
  r.err = slurp(o + ".err");
  return r;
}

pid_t spawn(const std::vector<std::string>& args, const std::string& log) {
  pid_t pid = fork();
  if (pid == 0) {
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    FILE* f = std::freopen(log.c_str(), "w", stderr);
    (void)f;
    execv(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

// Waits until path exists (true) or the child has exited / time ran out (false).
bool wait_for(const std::string& path, pid_t child, double seconds) {
  const auto t0 = std::chrono::steady_clock::now();
  while (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() < seconds) {
    if (fs::exists(path)) return true;
    int st = 0;
    if (waitpid(child, &st, WNOHANG) == child) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return false;
}

std::string fresh_dir(const std::string& name) {
  const std::string d =
      ::testing::TempDir() + "rockcut_cli_" + std::to_string(getpid()) + "_" + name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

nlohmann::json summary(const std::string& dir) {
  return nlohmann::json::parse(slurp(dir + "/summary.json"));
}

// One uninterrupted reference run, shared by the tests.
class Cli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    ref_ = new std::string(fresh_dir("reference"));
    const Result r = sh(quoted(cut_args(*ref_)), "reference");
    ASSERT_EQ(r.rc, 0) << r.err;
  }
  static void TearDownTestSuite() { delete ref_; }
  static std::string* ref_;
};
std::string* Cli::ref_ = nullptr;

}  // namespace

TEST_F(Cli, KillAndResumeIsBitIdentical) {
  const std::string dir = fresh_dir("killed");
  const pid_t pid = spawn(cut_args(dir), dir + "/../killed.log");
  // Kill once a crack map beyond the second frame exists: checkpoints exist, and frames
  // before and after the last checkpoint have been written.
  const bool reached = wait_for(dir + "/crackmap_0.20mm.png", pid, 60);
  kill(pid, SIGKILL);
  int st = 0;
  ASSERT_EQ(waitpid(pid, &st, 0), pid);
  ASSERT_TRUE(reached) << "the run ended before it could be killed";
  ASSERT_TRUE(WIFSIGNALED(st) && WTERMSIG(st) == SIGKILL);
  ASSERT_FALSE(fs::exists(dir + "/summary.json")) << "the run finished before the kill";
  ASSERT_TRUE(fs::exists(dir + "/checkpoint.bin"));

  std::vector<std::string> args = cut_args(dir);
  args.push_back("--resume");
  const Result r = sh(quoted(args), "resume");
  ASSERT_EQ(r.rc, 0) << r.err;
  const nlohmann::json a = summary(*ref_), b = summary(dir);
  EXPECT_TRUE(b.at("resumed").get<bool>());
  ASSERT_TRUE(a.contains("state_hash")) << "summary.json lacks state_hash";
  EXPECT_EQ(a.at("state_hash"), b.at("state_hash"));
  EXPECT_EQ(a.at("cracks"), b.at("cracks"));
  EXPECT_EQ(a.at("steps"), b.at("steps"));
  EXPECT_EQ(slurp(*ref_ + "/history.csv"), slurp(dir + "/history.csv"));
  EXPECT_EQ(slurp(*ref_ + "/cracks.csv"), slurp(dir + "/cracks.csv"));
  EXPECT_EQ(slurp(*ref_ + "/chip_history.csv"), slurp(dir + "/chip_history.csv"));
  EXPECT_EQ(a.at("fragments"), b.at("fragments"));
  EXPECT_EQ(a.at("stages"),
            b.at("stages"));  // the zone gathered before the kill is in the checkpoint
  // The final checkpoints hold the same Model, bit for bit.
  rockcut::Model ma, mb;
  nlohmann::json ja, jb;
  std::string ta, tb;
  ASSERT_TRUE(rockcut::load_checkpoint(*ref_, ma, ja, ta));
  ASSERT_TRUE(rockcut::load_checkpoint(dir, mb, jb, tb));
  EXPECT_EQ(rockcut::model_hash(ma), rockcut::model_hash(mb));
  EXPECT_EQ(ja.at("hist"), jb.at("hist"));
  EXPECT_EQ(ja.at("left_body_at"), jb.at("left_body_at"));
  EXPECT_EQ(ja.at("chip_hist"), jb.at("chip_hist"));
}

// Needs cut_run.cpp to open the results with ResultsWriter::resume on --resume.
TEST_F(Cli, ResumedResultsKeepTheFramesBeforeTheCheckpoint) {
  const std::string dir = fresh_dir("killed_h5");
  const pid_t pid = spawn(cut_args(dir), dir + "/../killed_h5.log");
  const bool reached = wait_for(dir + "/crackmap_0.20mm.png", pid, 60);
  kill(pid, SIGKILL);
  int st = 0;
  waitpid(pid, &st, 0);
  ASSERT_TRUE(reached);
  std::vector<std::string> args = cut_args(dir);
  args.push_back("--resume");
  ASSERT_EQ(sh(quoted(args), "resume_h5").rc, 0);
  const Result ia = sh("'" + kBin + "' info '" + *ref_ + "/results.h5'", "info_a");
  const Result ib = sh("'" + kBin + "' info '" + dir + "/results.h5'", "info_b");
  ASSERT_EQ(ib.rc, 0) << ib.err;
  auto frames_line = [](const std::string& s) {
    return s.substr(s.find("frames"), s.find('\n', s.find("frames")) - s.find("frames"));
  };
  EXPECT_EQ(frames_line(ia.out), frames_line(ib.out))
      << "frames written before the checkpoint were lost";
  EXPECT_FALSE(fs::exists(dir + "/results.h5.partial"));
}

TEST_F(Cli, SigtermLeavesCompleteOutputs) {
  const std::string dir = fresh_dir("sigterm");
  const pid_t pid = spawn(cut_args(dir), dir + "/../sigterm.log");
  const bool reached = wait_for(dir + "/checkpoint.bin", pid, 60);
  kill(pid, SIGTERM);
  int st = 0;
  ASSERT_EQ(waitpid(pid, &st, 0), pid);
  ASSERT_TRUE(reached) << "the run ended before the signal";
  ASSERT_TRUE(WIFEXITED(st));
  EXPECT_EQ(WEXITSTATUS(st), 128 + SIGTERM);
  const nlohmann::json j = summary(dir);
  EXPECT_TRUE(j.at("interrupted").get<bool>());
  EXPECT_LT(j.at("steps").get<int64_t>(), summary(*ref_).at("steps").get<int64_t>());
  rockcut::Model m;
  nlohmann::json drv;
  std::string toml;
  ASSERT_TRUE(rockcut::load_checkpoint(dir, m, drv, toml));
  EXPECT_EQ(drv.at("steps"), j.at("steps"));
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string n = e.path().filename().string();
    EXPECT_EQ(n.find(".tmp"), std::string::npos) << n << " left behind";
    EXPECT_EQ(n.find(".partial"), std::string::npos) << n << " left behind";
  }
  EXPECT_TRUE(fs::exists(dir + "/history.csv"));
  EXPECT_EQ(sh("'" + kBin + "' info '" + dir + "/results.h5'", "sigterm_info").rc, 0);
}

TEST_F(Cli, TruncatedFilesAreRefusedWithTheirName) {
  const std::string dir = fresh_dir("truncated");
  struct Case {
    std::string src, dst;
  };
  for (const Case& c : {Case{*ref_ + "/results.h5", dir + "/half.h5"},
                        Case{*ref_ + "/checkpoint.bin", dir + "/half.bin"}}) {
    const std::string bytes = slurp(c.src);
    ASSERT_GT(bytes.size(), 1000u);
    std::ofstream(c.dst, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
    const Result info = sh("'" + kBin + "' info '" + c.dst + "'", "trunc_info");
    EXPECT_NE(info.rc, 0) << info.out;
    EXPECT_NE(info.err.find(c.dst), std::string::npos) << info.err;
    const Result render = sh(
        "'" + kBin + "' render '" + c.dst + "' --last --out '" + dir + "/x.png'", "trunc_render");
    EXPECT_NE(render.rc, 0);
    EXPECT_NE(render.err.find(c.dst), std::string::npos) << render.err;
    EXPECT_FALSE(fs::exists(dir + "/x.png"));
  }
  // A damaged folder is described, with the damage named.
  fs::copy_file(dir + "/half.bin", dir + "/checkpoint.bin");
  const Result folder = sh("'" + kBin + "' info '" + dir + "'", "trunc_folder");
  EXPECT_NE(folder.out.find("DAMAGED"), std::string::npos) << folder.out;
}

TEST_F(Cli, InfoDescribesResultsCheckpointAndFolder) {
  const Result h5 = sh("'" + kBin + "' info '" + *ref_ + "/results.h5'", "info_h5");
  ASSERT_EQ(h5.rc, 0) << h5.err;
  EXPECT_NE(h5.out.find("frames   5"), std::string::npos) << h5.out;
  const Result ck = sh("'" + kBin + "' info '" + *ref_ + "/checkpoint.bin'", "info_ck");
  ASSERT_EQ(ck.rc, 0) << ck.err;
  char hash[32];
  std::snprintf(hash, sizeof hash, "%016llx",
                static_cast<unsigned long long>(summary(*ref_).at("state_hash").get<uint64_t>()));
  EXPECT_NE(ck.out.find(hash), std::string::npos) << ck.out;
  const Result dir = sh("'" + kBin + "' info '" + *ref_ + "'", "info_dir");
  ASSERT_EQ(dir.rc, 0) << dir.err;
  EXPECT_NE(dir.out.find("summary.json"), std::string::npos);
  EXPECT_NE(dir.out.find("rockcut checkpoint"), std::string::npos);
  EXPECT_NE(sh("'" + kBin + "' info '" + *ref_ + "/history.csv'", "info_csv").rc, 0);
}

TEST_F(Cli, RenderDrawsEveryModeAtTheRequestedSize) {
  const std::string dir = fresh_dir("render");
  for (const char* mode : {"plain", "fragment", "broken_bonds", "displacement", "speed"}) {
    const std::string png = dir + "/" + mode + ".png";
    const Result r = sh("'" + kBin + "' render '" + *ref_ + "/results.h5' --last --mode " + mode +
                            " --size 320x240 --out '" + png + "'",
                        "render");
    ASSERT_EQ(r.rc, 0) << r.err;
    const rockcut::render::Image img = rockcut::render::read_png(png);
    EXPECT_EQ(img.width, 320);
    EXPECT_EQ(img.height, 240);
  }
  // A window, a frame by penetration, no overlay; bad options refused.
  const std::string base =
      "'" + kBin + "' render '" + *ref_ + "/results.h5' --out '" + dir + "/w.png' ";
  EXPECT_EQ(sh(base + "--penetration 0.3 --window 0,-10,15,1 --size 200x100 --no-overlay", "w").rc,
            0);
  EXPECT_EQ(rockcut::render::read_png(dir + "/w.png").width, 200);
  EXPECT_NE(sh(base + "--frame 99", "f99").rc, 0);
  EXPECT_NE(sh(base + "--last --mode rainbow", "mode").rc, 0);
  EXPECT_NE(sh(base + "--last --size 10x", "size").rc, 0);
  EXPECT_NE(sh(base + "--last --frame 1", "both").rc, 0);
  // Different frames give different pictures.
  sh(base + "--frame 0 --size 320x200", "f0");
  const auto f0 = rockcut::render::read_png(dir + "/w.png");
  sh(base + "--frame 4 --size 320x200", "f4");
  const auto f4 = rockcut::render::read_png(dir + "/w.png");
  EXPECT_GT(rockcut::render::compare_images(f0, f4, 8).frac_differing, 0.0);
}

TEST_F(Cli, DocumentedH5pySnippetReadsACutsResults) {
  if (std::system("/usr/bin/python3 -c 'import h5py' >/dev/null 2>&1") != 0)
    GTEST_SKIP() << "/usr/bin/python3 lacks h5py";
  const std::string doc = slurp(kRoot + "/docs/user/results-format.md");
  const size_t a = doc.find("```python\n"), b = doc.find("```", a + 10);
  ASSERT_NE(a, std::string::npos);
  std::string code = doc.substr(a + 10, b - a - 10);
  const size_t at = code.find("\"results.h5\"");
  ASSERT_NE(at, std::string::npos);
  code.replace(at, 12, "\"" + *ref_ + "/results.h5\"");
  code +=
      "assert xy.shape == (len(r), 2) and len(steps) == 5, (xy.shape, steps)\n"
      "assert len(cracks['x']) > 0 and len(hist['Fc_N']) > 10 and 'cut' in scene\n"
      "print('ok', len(steps), len(r))\n";
  const std::string py = fresh_dir("h5py") + "/snippet.py";
  std::ofstream(py) << code;
  const Result r = sh("/usr/bin/python3 '" + py + "'", "h5py");
  EXPECT_EQ(r.rc, 0) << r.err;
  EXPECT_EQ(r.out.rfind("ok 5", 0), 0u) << r.out;
}

TEST(CliDocs, SceneKeysDocumentIsTheBinarysSceneHelp) {
  const Result r = sh("'" + kBin + "' scene-help", "scene_help");
  ASSERT_EQ(r.rc, 0);
  EXPECT_EQ(slurp(kRoot + "/docs/user/scene-keys.md"), r.out)
      << "docs/user/scene-keys.md is stale: regenerate with  build/rockcut scene-help > "
         "docs/user/scene-keys.md";
}
