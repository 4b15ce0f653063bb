// rockcut: bad input, tried as a user and as an adversary would (issue 21, items 2, 3, 4,
// 6, 7 and 12), on the built binary: each case gets a clear error naming the file, key or
// field and a non-zero exit, or (a cache) is rebuilt with a message; never a crash, a
// hang or a false success. Label `faults`. ROCKCUT_TEST_BINARY runs the same cases on
// another build (e.g. an older commit's, to see them fail there).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "io/checkpoint.hpp"
#include "io/h5file.hpp"
#include "io/results_h5.hpp"

namespace fs = std::filesystem;

namespace {

const std::string kBin =
    std::getenv("ROCKCUT_TEST_BINARY") ? std::getenv("ROCKCUT_TEST_BINARY") : ROCKCUT_BINARY;
const std::string kData = ROCKCUT_TEST_DATA;
const std::string kRoot = kData + "/../..";

std::string slurp(const std::string& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void spit(const std::string& p, const std::string& t) { std::ofstream(p, std::ios::binary) << t; }

std::string fresh_dir(const std::string& name) {
  const std::string d =
      ::testing::TempDir() + "rockcut_bad_" + std::to_string(getpid()) + "_" + name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

struct Result {
  int rc = -1;
  std::string out, err;
  double seconds = 0;
};

std::string q(const std::string& s) {
  std::string o = "'";
  for (char c : s) o += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return o + "'";
}

// Runs the binary with args, killed after two minutes (a hang is a failure, not a stuck
// test: rc 124); rc 128 + N for a signal N.
Result run_bin(const std::vector<std::string>& args, const std::string& tag) {
  std::string cmd = "timeout -k 5 120 " + q(kBin);
  for (const auto& a : args) cmd += " " + q(a);
  const std::string o =
      ::testing::TempDir() + "rockcut_bad_" + std::to_string(getpid()) + "_" + tag;
  const auto t0 = std::chrono::steady_clock::now();
  const int st = std::system((cmd + " >" + q(o + ".out") + " 2>" + q(o + ".err")).c_str());
  Result r;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.rc = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
  r.out = slurp(o + ".out");
  r.err = slurp(o + ".err");
  return r;
}

void expect_has(const std::string& msg, std::initializer_list<std::string> parts) {
  for (const std::string& p : parts)
    EXPECT_NE(msg.find(p), std::string::npos) << "'" << p << "' not in: " << msg;
}

// A refusal: a plain non-zero exit (no signal), no library text, the parts named.
void expect_refused(const Result& r, std::initializer_list<std::string> parts) {
  EXPECT_NE(r.rc, 0) << r.err;
  EXPECT_LT(r.rc, 128) << "killed by a signal: " << r.err;
  EXPECT_EQ(r.err.find("_M_"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("json.exception"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("std::bad_alloc"), std::string::npos) << r.err;
  expect_has(r.err, parts);
}

// A cut of ~250 discs to 0.1 mm: a second or two.
std::vector<std::string> tiny_cut(const std::string& out, std::vector<std::string> more = {}) {
  std::vector<std::string> a = {
      "run", kRoot + "/scenes/cut.toml", "--out", out, "--threads", "1", "--quiet"};
  for (const char* s :
       {"block.width_mm=20", "block.height_mm=12", "pick.cut_depth_mm=5",
        "cut.stop_penetration_mm=0.1", "output.movie_every_mm=0", "output.maps_at_mm=[0.05, 0.1]",
        "output.image_width_px=160", "output.image_height_px=100", "output.fragments_every_mm=0"})
    a.insert(a.end(), {"--set", s});
  a.insert(a.end(), {"--set", "material=" + kData + "/prov5.toml"});
  for (auto& m : more) a.insert(a.end(), {"--set", m});
  return a;
}

}  // namespace

// Item 2: a checkpoint with a valid checksum but indices past the disc arrays, or
// particle arrays of unequal lengths, crashed --resume (SIGSEGV) and passed `info`.
TEST(BadInput, CraftedCheckpointsAreRefusedByResumeAndInfo) {
  const std::string dir = fresh_dir("ckpt");
  // Checkpoints every 1000 steps: checkpoint.prev.bin is one from the middle of the cut,
  // from which a resume steps on.
  ASSERT_EQ(run_bin(tiny_cut(dir, {"output.checkpoint_every=1000"}), "ckpt-run").rc, 0);
  rockcut::Model m;
  nlohmann::json driver;
  std::string scene;
  const std::string path = dir + "/" + rockcut::kCheckpointFile;
  const std::string prev = dir + "/" + rockcut::kCheckpointPrev;
  rockcut::parse_checkpoint(slurp(prev), prev, m, driver, scene);
  for (int variant = 0; variant < 2; ++variant) {
    rockcut::Model bad = m;
    if (variant == 0)
      bad.contacts.j.back() = 0xfffffff0u;  // far past the disc arrays
    else
      bad.p.vx.resize(bad.p.size() / 2);
    spit(path, rockcut::checkpoint_bytes(bad, driver, scene));
    fs::remove(prev);
    std::vector<std::string> args = tiny_cut(dir, {"output.checkpoint_every=1000"});
    args.push_back("--resume");
    const Result r = run_bin(args, "ckpt-resume");
    expect_refused(r, {path, variant == 0 ? "section contacts" : "section particles",
                       variant == 0 ? "field j[" : "field vx"});
    const Result i = run_bin({"info", path}, "ckpt-info");
    expect_refused(i, {path, variant == 0 ? "field j[" : "field vx"});
  }
}

// Item 3: a specimen cache that is damaged (0 discs hung; 10^9 claimed ended in
// std::bad_alloc; others ran as if nothing were wrong) or stale is rebuilt with a
// message, and the run gives the same results as with a good cache.
TEST(BadInput, DamagedOrStaleSpecimenCachesAreRebuilt) {
  const std::string dir = fresh_dir("cache");
  const std::string cache = dir + "/cache.txt";
  ASSERT_EQ(run_bin(tiny_cut(dir + "/a", {"block.specimen_file=" + cache}), "cache-a").rc, 0);
  const std::string good = slurp(cache), cracks = slurp(dir + "/a/cracks.csv");
  ASSERT_NE(good.find("recipe_hash "), std::string::npos);
  const size_t discs_at = good.find("\ndiscs ") + 1, line_end = good.find('\n', discs_at);
  const std::string head = good.substr(0, discs_at), tail = good.substr(line_end);
  const std::vector<std::pair<std::string, std::string>> variants = {
      {"zero", head + "discs 0\nend 0000000000000000\n"},
      {"billion", head + "discs 1000000000" + tail},
      {"truncated", good.substr(0, good.size() - 40)},
      {"radius", head + good.substr(discs_at, line_end - discs_at) + "\n0.001 -0.001 0.5" +
                     tail.substr(tail.find('\n', 1))},
      {"stale", [&] {
         std::string s = good;
         s.replace(s.find("\nseed "), 7, "\nseed 9");
         return s;
       }()}};
  for (const auto& [name, text] : variants) {
    spit(cache, text);
    const std::string out = dir + "/" + name;
    const Result r = run_bin(tiny_cut(out, {"block.specimen_file=" + cache}), "cache-" + name);
    EXPECT_EQ(r.rc, 0) << name << ": " << r.err;
    expect_has(r.err, {"specimen cache not used", cache});
    EXPECT_EQ(slurp(out + "/cracks.csv"), cracks) << name;
    // Rebuilt: the same discs again (the header's timing differs).
    const std::string again = slurp(cache);
    EXPECT_EQ(again.substr(again.find("\ndiscs ")), good.substr(good.find("\ndiscs "))) << name;
  }
  // A file that is no specimen is somebody's: refused, not overwritten.
  spit(cache, "my notes\n");
  expect_refused(run_bin(tiny_cut(dir + "/n", {"block.specimen_file=" + cache}), "cache-notes"),
                 {cache, "not a rockcut specimen file"});
  EXPECT_EQ(slurp(cache), "my notes\n");
}

// Item 4: a block of millions of discs ran for minutes without a word; 10^12 ended in
// std::bad_alloc. Now the estimate is refused at once, naming the key that raises it;
// generation shows progress.
TEST(BadInput, HugeSpecimensAreRefusedBeforeBuildingAndGenerationShowsProgress) {
  const std::string dir = fresh_dir("size");
  Result r = run_bin({"run", kRoot + "/scenes/cut.toml", "--out", dir + "/a", "--set",
                      "block.width_mm=2000", "--set", "block.height_mm=2000"},
                     "size-cut");
  expect_refused(r, {"scenes/cut.toml", "million discs", "GB of memory", "--max-discs N"});
  EXPECT_LT(r.seconds, 5.0);
  r = run_bin({"run", kRoot + "/scenes/cut.toml", "--out", dir + "/b", "--set",
               "block.width_mm=2000", "--set", "block.height_mm=2000", "--set",
               "block.rmin_mm=0.001", "--set", "block.rmax_mm=0.001"},
              "size-cut-huge");
  expect_refused(r, {"billion discs", "--max-discs"});
  r = run_bin(
      {"run", kRoot + "/scenes/box.toml", "--out", dir + "/c", "--set", "box.width_mm=1e5", "--set",
       "box.height_mm=1e5", "--set", "box.rmin_mm=0.001", "--set", "box.rmax_mm=0.001"},
      "size-box");
  expect_refused(r, {"the box needs", "--max-discs"});
  // The limit is the run's (a flag, not a scene key: finished sweep rows stay finished).
  std::vector<std::string> small = tiny_cut(dir + "/e");
  small.insert(small.end(), {"--max-discs", "50"});
  expect_refused(run_bin(small, "size-limit"), {"above the limit of 50 discs"});
  small.back() = "400";
  EXPECT_EQ(run_bin(small, "size-raised").rc, 0);
  r = run_bin({"calibrate", "--rock", "rock5", "--rmin-mm", "0.01", "--rmax-mm", "0.01",
               "--out-dir", dir + "/cal", "--quiet"},
              "size-cal");
  expect_refused(r, {"--max-discs", "above the limit"});
  EXPECT_LT(r.seconds, 5.0);
  // Without --quiet the generation reports (at least its final line).
  std::vector<std::string> a = tiny_cut(dir + "/d");
  a.erase(std::find(a.begin(), a.end(), "--quiet"));
  r = run_bin(a, "size-progress");
  EXPECT_EQ(r.rc, 0) << r.err;
  expect_has(r.err, {"specimen generation: step ", " discs ", "done in"});
}

// Item 6: scene paths that are not regular files ran a default scene.
TEST(BadInput, ScenePathsThatAreNotFilesAreRefused) {
  const std::string dir = fresh_dir("paths");
  for (const std::string& p :
       {std::string("/tmp"), std::string("/proc/self/mem"), std::string("/dev/zero")}) {
    const Result r = run_bin({"run", p, "--out", dir + "/o", "--quiet"}, "path");
    expect_refused(r, {p, "scene file"});
    EXPECT_LT(r.seconds, 5.0) << p;
    EXPECT_FALSE(fs::exists(dir + "/o/summary.json")) << p;
  }
  // Valid TOML the old guard refused: a BOM, non-ASCII, an apostrophe before brackets.
  spit(dir + "/utf8.toml",
       "\xEF\xBB\xBFscene = \"box\"\ntitle = \"gr\xC3\xA8s d'[Alsace]\"\n[box]\nsteps = "
       "20\nwidth_mm = 5.0\nheight_mm = 5.0\nrelax_steps = 10\n");
  const Result ok = run_bin({"run", dir + "/utf8.toml", "--out", dir + "/u", "--quiet"}, "utf8");
  EXPECT_EQ(ok.rc, 0) << ok.err;
  const Result set = run_bin({"run", dir + "/utf8.toml", "--out", dir + "/v", "--quiet", "--set",
                              "sim.gravity_m_s2=[0 -9.81]"},
                             "badset");
  expect_refused(set, {"sim.gravity_m_s2", "list of numbers"});
}

// Item 7: a newline in a sweep value split its jobs.txt line; --emit let a column that is
// no scene key through; a BOM in the header hid the scene column.
TEST(BadInput, SweepTablesAreCheckedBeforeAnythingRunsOrIsEmitted) {
  const std::string dir = fresh_dir("sweep");
  spit(dir + "/box.toml",
       "scene = \"box\"\n[box]\nsteps = 20\nwidth_mm = 5.0\nheight_mm = 5.0\nrelax_steps = 10\n");
  spit(dir + "/bad.csv", "scene,seed,box.stpes\nbox.toml,1,20\nbox.toml,2,30\n");
  Result r =
      run_bin({"sweep", dir + "/bad.csv", "--out", dir + "/o1", "--emit", "slurm"}, "sweep-emit");
  expect_refused(r, {"bad.csv", "row-000", "box.stpes", "unknown key"});
  EXPECT_FALSE(fs::exists(dir + "/o1/jobs.txt"));
  r = run_bin({"sweep", dir + "/bad.csv", "--out", dir + "/o2", "--quiet"}, "sweep-run");
  expect_refused(r, {"box.stpes"});
  EXPECT_FALSE(fs::exists(dir + "/o2/row-000"));
  spit(dir + "/nl.toml", "scene = \"box.toml\"\n[[row]]\nseed = 1\ntitle = \"two\\nlines\"\n");
  r = run_bin({"sweep", dir + "/nl.toml", "--out", dir + "/o3", "--emit", "parallel"}, "sweep-nl");
  expect_refused(r, {"nl.toml", "title", "newline"});
  EXPECT_FALSE(fs::exists(dir + "/o3/jobs.txt"));
  spit(dir + "/bom.csv", "\xEF\xBB\xBFscene,seed\nbox.toml,1\nbox.toml,2\n");
  r = run_bin({"sweep", dir + "/bom.csv", "--out", dir + "/o4", "--emit", "parallel", "--max-discs",
               "2000000"},
              "sweep-bom");
  EXPECT_EQ(r.rc, 0) << r.err;
  const std::string jobs = slurp(dir + "/o4/jobs.txt");
  EXPECT_EQ(std::count(jobs.begin(), jobs.end(), '\n'), 2) << jobs;
  EXPECT_NE(jobs.find(" --max-discs 2000000 "), std::string::npos) << jobs;
}

// Item 12: calibrate's arguments are checked before its minutes of lab runs.
TEST(BadInput, CalibrateArgumentsAreCheckedBeforeWork) {
  const std::string dir = fresh_dir("cal");
  Result r = run_bin(
      {"calibrate", "--rock", "rock5", "--name", "../escaped", "--out-dir", dir + "/m", "--quiet"},
      "cal-name");
  expect_refused(r, {"--name", "../escaped"});
  EXPECT_FALSE(fs::exists(dir + "/escaped.toml"));
  EXPECT_LT(r.seconds, 5.0);
  spit(dir + "/file", "x");
  r = run_bin({"calibrate", "--rock", "rock5", "--out-dir", dir + "/file", "--quiet"}, "cal-dir");
  expect_refused(r, {"--out-dir", "not a folder"});
  EXPECT_LT(r.seconds, 5.0);
  r = run_bin(
      {"calibrate", "--rock", "rock5", "--ucs-MPa", "100", "--out-dir", dir + "/m", "--quiet"},
      "cal-rock");
  expect_refused(r, {"--rock", "not both"});
  EXPECT_LT(r.seconds, 5.0);
  // The held-out check: its seeds are given, none is a fitted one, and it takes no targets.
  r = run_bin({"calibrate", "--check", "rock5", "--out-dir", dir + "/m"}, "cal-check");
  expect_refused(r, {"--check", "--held-out-seeds"});
  r = run_bin({"calibrate", "--check", "rock5", "--held-out-seeds", "4,2", "--seeds", "1,2,3",
               "--out-dir", dir + "/m"},
              "cal-check-seed");
  expect_refused(r, {"seed 2", "fitted"});
  // Without --seeds, the fitted seeds are 1 ... N, N the file's calibration.seeds (3 here).
  r = run_bin(
      {"calibrate", "--check", "rock5-fine", "--held-out-seeds", "3", "--out-dir", dir + "/m"},
      "cal-check-default-seeds");
  expect_refused(r, {"seed 3", "fitted"});
  // rock5 is fitted on 1 ... 8.
  r = run_bin({"calibrate", "--check", "rock5", "--held-out-seeds", "8", "--out-dir", dir + "/m"},
              "cal-check-default-seeds-8");
  expect_refused(r, {"seed 8", "fitted"});
  r = run_bin({"calibrate", "--check", "rock5", "--rock", "rock5", "--held-out-seeds", "4",
               "--out-dir", dir + "/m"},
              "cal-check-rock");
  expect_refused(r, {"--check", "--rock"});
  r = run_bin({"calibrate", "--check", "rock5", "--friction", "0.3", "--held-out-seeds", "4",
               "--out-dir", dir + "/m"},
              "cal-check-friction");
  expect_refused(r, {"--check", "--friction"});
  r = run_bin({"calibrate", "--check", dir + "/none.toml", "--held-out-seeds", "4", "--out-dir",
               dir + "/m"},
              "cal-check-missing");
  expect_refused(r, {dir + "/none.toml"});
  EXPECT_FALSE(fs::exists(dir + "/m/rock5-heldout.md"));
}

// Item 12: material = "/etc" reported "kn_N_per_m missing"; a NUL in the title truncated
// the scene stored in results.h5, so that --resume threw the results away.
TEST(BadInput, SmallerHoles) {
  const std::string dir = fresh_dir("holes");
  spit(dir + "/file", "x");
  Result r = run_bin(tiny_cut(dir + "/file"), "out-file");
  expect_refused(r, {"--out", "not a folder"});
  r = run_bin(tiny_cut(dir + "/etc", {"material=/etc"}), "etc");
  expect_refused(r, {"/etc", "is a directory"});
  EXPECT_EQ(r.err.find("kn_N_per_m"), std::string::npos) << r.err;
  spit(dir + "/nul.toml", "scene = \"cut\"\ntitle = \"before\\u0000after\"\n");
  std::vector<std::string> a = tiny_cut(dir + "/nul");
  a[1] = dir + "/nul.toml";
  ASSERT_EQ(run_bin(a, "nul-run").rc, 0);
  const size_t frames = rockcut::ResultsReader(dir + "/nul/results.h5").frames();
  a.push_back("--resume");
  r = run_bin(a, "nul-resume");
  EXPECT_EQ(r.rc, 0) << r.err;
  EXPECT_EQ(r.err.find("started anew"), std::string::npos) << r.err;
  EXPECT_EQ(rockcut::ResultsReader(dir + "/nul/results.h5").frames(), frames);
}

// A study sets each run's rock itself: scenes/cut-pb.toml (material = "rock5-pb") ran as
// rock5, its key ignored. Now refused before anything runs, naming the way to the variant.
TEST(BadInput, StudyRefusesASceneOfAnotherRock) {
  const std::string dir = fresh_dir("study-rock");
  for (const std::string kind : {"corner-radius", "rock-strength"}) {
    const Result r = run_bin({"study", kind, "--scene", kRoot + "/scenes/cut-pb.toml", "--seeds",
                              "1", "--quick", "--out", dir + "/" + kind},
                             "study-" + kind);
    expect_refused(r, {"cut-pb.toml", "material = \"rock5-pb\"", "--material-suffix"});
    EXPECT_FALSE(fs::exists(dir + "/" + kind + "/runs")) << kind;
  }
  // A suffix names the rocks outright, whatever the scene's: the default scene (rock5) with
  // a suffix gets past the check to the variant's own lookup.
  const Result r = run_bin({"study", "corner-radius", "--material-suffix", "-none", "--seeds", "1",
                            "--quick", "--out", dir + "/suffix"},
                           "study-suffix");
  expect_refused(r, {"rock1-none"});
  EXPECT_EQ(r.err.find("sets the rock of every run"), std::string::npos) << r.err;
}
