// rockcut under faults (issue 21, items 1, 5, 8, 9, 10, 11), on the built binary and a
// tiny cut (about 100 discs, 7,500 steps): a full disk or a failed write at every output,
// targets that are not regular files, two runs into one folder, a kill at any point and
// --resume, failed runs, `rockcut info DIR`. Faults come from a small tmpfs (mounted when
// the test runs as root, skipped otherwise) and from io/atomic_file's injection hook
// ROCKCUT_FAIL_WRITE (NAME[@N][:ERRNO|:KILL]).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <thread>

#include "io/checkpoint.hpp"
#include "io/results_h5.hpp"

namespace fs = std::filesystem;

namespace {

const std::string kBin = ROCKCUT_BINARY;
const std::string kRoot = std::string(ROCKCUT_TEST_DATA) + "/../..";

std::string work_dir(const std::string& name) {
  const fs::path p =
      fs::temp_directory_path() / ("rockcut_faults_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p.string();
}

std::string slurp(const std::string& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The tiny cut: two crack maps (0.1, 0.2 mm), plots, a movie when asked, results.h5,
// a checkpoint every 1,000 steps (frames at steps 4,519 and 7,531).
std::string tiny_cut(const std::string& out, const std::string& extra = "") {
  std::string c =
      "'" + kBin + "' run '" + kRoot + "/scenes/cut.toml' --out '" + out + "' --threads 1 --quiet";
  for (const char* s :
       {"block.width_mm=12", "block.height_mm=8", "pick.cut_depth_mm=3",
        "cut.stop_penetration_mm=0.2", "output.movie_every_mm=0", "output.maps_at_mm=[0.1,0.2]",
        "output.image_width_px=96", "output.image_height_px=64", "output.checkpoint_every=1000",
        "output.checkpoint_every_s=0"})
    c += std::string(" --set '") + s + "'";
  return c + " --set 'material=" + kRoot + "/tests/data/prov5.toml' " + extra;
}

struct Result {
  int rc = -1;  // exit code, or 128 + signal
  bool signaled = false;
  std::string out, err;
};

// Runs a shell command line, stdout and stderr captured apart.
Result sh(const std::string& cmd) {
  static int n = 0;
  const std::string o = fs::temp_directory_path().string() + "/rockcut_faults_sh_" +
                        std::to_string(getpid()) + "_" + std::to_string(n++);
  const int st = std::system((cmd + " >'" + o + ".out' 2>'" + o + ".err'").c_str());
  Result r;
  r.signaled = WIFSIGNALED(st) || (WIFEXITED(st) && WEXITSTATUS(st) > 128);
  r.rc = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
  r.out = slurp(o + ".out");
  r.err = slurp(o + ".err");
  fs::remove(o + ".out");
  fs::remove(o + ".err");
  return r;
}

nlohmann::json summary(const std::string& dir) {
  return nlohmann::json::parse(slurp(dir + "/summary.json"));
}

// Every leftover temp of an atomic write ("NAME.tmp.<pid>") in dir.
std::vector<std::string> temps_in(const std::string& dir) {
  std::vector<std::string> t;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string().find(".tmp.") != std::string::npos)
      t.push_back(e.path().filename().string());
  return t;
}

std::set<std::string> pngs_in(const std::string& dir) {
  std::set<std::string> s;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".png") s.insert(e.path().filename().string());
  return s;
}

// What every failed run must leave: a message naming a file of the folder, an exit code
// (no crash), no summary that claims success, and a loadable checkpoint if it has one.
void expect_clean_failure(const Result& r, const std::string& dir, const std::string& what) {
  EXPECT_NE(r.rc, 0) << what << ": exit 0\n" << r.err;
  EXPECT_FALSE(r.signaled) << what << ": died of a signal (" << r.rc << ")\n" << r.err;
  EXPECT_NE(r.err.find(dir + "/"), std::string::npos) << what << ": no file named\n" << r.err;
  if (fs::exists(dir + "/summary.json")) {
    EXPECT_NE(summary(dir).value("status", std::string("complete")), "complete")
        << what << ": a summary.json claims success";
  }
  for (const std::string& t : temps_in(dir)) ADD_FAILURE() << what << ": " << t << " left behind";
  if (fs::exists(dir + "/checkpoint.bin")) {
    rockcut::Model m;
    nlohmann::json drv;
    std::string toml;
    EXPECT_NO_THROW(rockcut::load_checkpoint(dir, m, drv, toml)) << what;
  }
}

// A tmpfs of the given size at a fresh mount point, unmounted when destroyed.
struct Tmpfs {
  std::string dir;
  bool ok = false;
  Tmpfs(const std::string& at, long kib) : dir(at) {
    fs::create_directories(dir);
    ok = geteuid() == 0 && std::system(("mount -t tmpfs -o size=" + std::to_string(kib) +
                                        "k tmpfs '" + dir + "' 2>/dev/null")
                                           .c_str()) == 0;
  }
  ~Tmpfs() {
    if (ok) std::system(("umount '" + dir + "'").c_str());
  }
};

}  // namespace

// Item 1: a cut into a full filesystem of every size from empty to just short of enough
// exits non-zero with the file named, never crashes, never writes a summary that claims
// success, and keeps its last checkpoint loadable (at 12f891a: SIGSEGV after "flush
// failed" on 0.2-1.6 MB, exit 0 with "interrupted": false above).
TEST(Faults, FullDiskAtEverySizeFailsCleanly) {
  const std::string w = work_dir("tmpfs");
  {
    Tmpfs probe(w + "/probe", 64);
    if (!probe.ok) GTEST_SKIP() << "cannot mount a tmpfs (needs root)";
  }
  const bool ffmpeg = std::system("command -v ffmpeg >/dev/null 2>&1") == 0;
  long kib = 4;
  bool succeeded = false;
  int failures = 0;
  // 4, 16, 32, 64 KiB, then every 128 KiB until the cut has room.
  for (; kib < 4096 && !succeeded; kib = kib < 64 ? (kib < 16 ? 16 : 2 * kib) : kib + 128) {
    Tmpfs t(w + "/fs" + std::to_string(kib), kib);
    ASSERT_TRUE(t.ok);
    const std::string out = t.dir + "/out";
    const Result r = sh(tiny_cut(out, "--set output.movie_every_mm=0.05"));
    if (r.rc == 0 && fs::exists(out + "/summary.json")) {
      succeeded = true;  // enough: the outputs are complete
      EXPECT_EQ(summary(out).at("status"), "complete");
      for (const char* f :
           {"results.h5", "history.csv", "cracks.csv", "chip_history.csv", "crackmap_0.10mm.png",
            "crackmap_0.20mm.png", "force.png", "cracks.png", "checkpoint.bin"})
        EXPECT_TRUE(fs::exists(out + "/" + f)) << kib << " KiB: " << f << " missing";
      if (ffmpeg) {
        EXPECT_TRUE(fs::exists(out + "/crack_movie.mp4")) << kib << " KiB";
      }
      break;
    }
    ++failures;
    expect_clean_failure(r, out, std::to_string(kib) + " KiB");
  }
  EXPECT_TRUE(succeeded) << "no size up to " << kib << " KiB was enough";
  EXPECT_GE(failures, 8);
}

// Item 1 without root: a write error injected at each output (ENOSPC, EIO), and a file
// size limit for the HDF5 results (RLIMIT_FSIZE: EFBIG), each end the run with the file
// named, exit 4, no summary, no temp left behind.
TEST(Faults, FailedWriteOfEveryOutputEndsTheRunNamingIt) {
  const std::string w = work_dir("inject");
  struct Case {
    std::string fault, file;
  };
  const std::vector<Case> cases = {{"specimen.txt", "specimen.txt"},
                                   {"checkpoint.bin@2", "checkpoint.bin"},
                                   {"crackmap_0.10mm.png:EIO", "crackmap_0.10mm.png"},
                                   {"history.csv", "history.csv"},
                                   {"force.png", "force.png"},
                                   {"cracks.csv:EIO", "cracks.csv"},
                                   {"results.xdmf", "results.xdmf"},
                                   {"summary.json", "summary.json"}};
  for (const Case& c : cases) {
    const std::string out = w + "/" + c.file;
    const Result r = sh("ROCKCUT_FAIL_WRITE='" + c.fault + "' " + tiny_cut(out));
    expect_clean_failure(r, out, c.fault);
    EXPECT_EQ(r.rc, 4) << c.fault << "\n" << r.err;
    EXPECT_NE(r.err.find(out + "/" + c.file), std::string::npos) << c.fault << "\n" << r.err;
    EXPECT_FALSE(fs::exists(out + "/summary.json")) << c.fault;
    EXPECT_TRUE(temps_in(out).empty()) << c.fault << ": " << temps_in(out).front();
  }
  // HDF5 writes its own file: a 300 KiB file size limit stops results.h5.partial.
  const std::string out = w + "/fsize";
  const Result r =
      sh("bash -c \"trap '' XFSZ; ulimit -f 300; exec " + tiny_cut(out) + "\" </dev/null");
  expect_clean_failure(r, out, "RLIMIT_FSIZE");
  EXPECT_NE(r.err.find("results.h5.partial"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out + "/summary.json"));
}

// Item 8: an output whose path exists and is not a regular file is refused, and the node
// stays what it was. A character device like /dev/full (made here with mknod when root,
// never /dev/full itself), a FIFO and a folder; for `render --out` and for a run's file.
TEST(Faults, OutputsRefuseTargetsThatAreNotRegularFiles) {
  const std::string w = work_dir("targets");
  const std::string ref = w + "/ref";
  ASSERT_EQ(sh(tiny_cut(ref)).rc, 0);
  std::vector<std::string> targets = {w + "/fifo.png", w + "/folder.png"};
  ASSERT_EQ(mkfifo(targets[0].c_str(), 0644), 0);
  fs::create_directories(targets[1]);
  if (geteuid() == 0 && mknod((w + "/full").c_str(), S_IFCHR | 0666, makedev(1, 7)) == 0)
    targets.push_back(w + "/full");
  for (const std::string& t : targets) {
    struct stat before;
    ASSERT_EQ(stat(t.c_str(), &before), 0);
    const Result r = sh("'" + kBin + "' render '" + ref + "/results.h5' --last --out '" + t + "'");
    EXPECT_NE(r.rc, 0) << t;
    EXPECT_NE(r.err.find(t), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("not a regular file"), std::string::npos) << r.err;
    struct stat after;
    ASSERT_EQ(stat(t.c_str(), &after), 0);
    EXPECT_EQ(before.st_mode, after.st_mode) << t << " was replaced";
    EXPECT_EQ(before.st_rdev, after.st_rdev) << t << " was replaced";
  }
  // A run whose history.csv is a folder stops naming it; the folder stays.
  const std::string out = w + "/run";
  fs::create_directories(out + "/history.csv");
  const Result r = sh(tiny_cut(out));
  expect_clean_failure(r, out, "history.csv is a folder");
  EXPECT_NE(r.err.find(out + "/history.csv"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::is_directory(out + "/history.csv"));
}

// Item 5: a second run, or a resume, into a folder a run is writing stops within a second
// (beyond the program's start) naming the other process; the first completes unharmed (the
// same cracks as alone).
TEST(Faults, SecondRunIntoABusyFolderStopsAtOnce) {
  const std::string w = work_dir("lock");
  const std::string alone = w + "/alone", dir = w + "/busy";
  // Cut further than the other tests, so that the first run is still going when the
  // second comes.
  const std::string longer = "--set cut.stop_penetration_mm=1.5";
  ASSERT_EQ(sh(tiny_cut(alone, longer)).rc, 0);
  auto seconds_of = [](const std::string& cmd, Result* r) {
    const auto s0 = std::chrono::steady_clock::now();
    *r = sh(cmd);
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - s0).count();
  };
  // The program's own start (two execs, the libraries) is not the lock's doing: on a
  // loaded machine it alone can take a second, so the second run is timed against it.
  Result v;
  const double startup = std::max(seconds_of("'" + kBin + "' --version", &v),
                                  seconds_of("'" + kBin + "' --version", &v));
  const pid_t first = fork();
  if (first == 0) {
    const std::string cmd = "exec " + tiny_cut(dir, longer) + " 2>'" + w + "/first.err'";
    execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  // The first run is under way once its specimen is written.
  const auto t0 = std::chrono::steady_clock::now();
  while (!fs::exists(dir + "/specimen.txt") &&
         std::chrono::steady_clock::now() - t0 < std::chrono::seconds(60))
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ASSERT_TRUE(fs::exists(dir + "/specimen.txt"));
  for (const char* extra : {"", "--resume"}) {
    Result r;
    const double secs = seconds_of(tiny_cut(dir, longer + " " + extra), &r);
    int st = 0;
    ASSERT_EQ(waitpid(first, &st, WNOHANG), 0) << "the first run ended before the second began";
    EXPECT_NE(r.rc, 0) << extra;
    EXPECT_NE(r.err.find("in use by another rockcut run"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(dir), std::string::npos) << r.err;
    // The first run's pid: the shell exec'd rockcut, which re-executes itself in place.
    EXPECT_NE(r.err.find("pid " + std::to_string(first)), std::string::npos) << r.err;
    EXPECT_LT(secs, startup + 1.0) << "the second run took " << secs << " s to stop (" << startup
                                   << " s to start the program)";
  }
  int st = 0;
  ASSERT_EQ(waitpid(first, &st, 0), first);
  ASSERT_TRUE(WIFEXITED(st));
  EXPECT_EQ(WEXITSTATUS(st), 0) << slurp(w + "/first.err");
  EXPECT_EQ(summary(dir).at("status"), "complete");
  EXPECT_EQ(slurp(alone + "/cracks.csv"), slurp(dir + "/cracks.csv"));
  EXPECT_EQ(slurp(alone + "/history.csv"), slurp(dir + "/history.csv"));
  EXPECT_NO_THROW(rockcut::ResultsReader(dir + "/results.h5"));
}

// Item 9: after SIGKILL at any point (mid-run while a crack map is written, at a
// checkpoint, after the last checkpoint while the last map is still being written, at the
// plots, before the summary), --resume leaves every picture the uninterrupted run leaves, no temp,
// and a summary that counts the crack maps there (at 12f891a: crack_maps 0, the last map never
// drawn, cracks.csv.tmp.<pid> left). The killed run's lock does not block the resume.
TEST(Faults, ResumeAfterAKillAtAnyPointKeepsEveryPicture) {
  const std::string w = work_dir("kill");
  const std::string ref = w + "/ref";
  ASSERT_EQ(sh(tiny_cut(ref)).rc, 0);
  const std::set<std::string> want = pngs_in(ref);
  ASSERT_EQ(want.size(), 4u);  // two crack maps, force.png, cracks.png
  struct Case {
    std::string name, faults;
  };
  for (const Case& c : std::vector<Case>{
           {"map", "crackmap_0.20mm.png:KILL"},
           {"checkpoint", "checkpoint.bin@3:KILL"},
           // The case: the last crack map is still being written (a slow disk) when
           // the run ends and checkpoints, and the kill comes before the tables.
           {"end", "crackmap_0.20mm.png:DELAY,history.csv:KILL"},
           {"plots", "force.png:KILL"},
           {"summary", "summary.json:KILL"}}) {
    const std::string dir = w + "/" + c.name;
    const std::string& at = c.faults;
    const Result k = sh("ROCKCUT_FAIL_WRITE='" + at + "' " + tiny_cut(dir));
    ASSERT_EQ(k.rc, 128 + SIGKILL) << at << ": the run was not killed there\n" << k.err;
    ASSERT_FALSE(fs::exists(dir + "/summary.json")) << at;
    const Result r = sh(tiny_cut(dir, "--resume"));
    ASSERT_EQ(r.rc, 0) << at << "\n" << r.err;
    EXPECT_EQ(pngs_in(dir), want) << at;
    EXPECT_TRUE(temps_in(dir).empty()) << at << ": " << temps_in(dir).front();
    const nlohmann::json j = summary(dir);
    EXPECT_EQ(j.at("images").at("crack_maps"), 2) << at;
    EXPECT_EQ(j.at("images").at("plots").size(), 2u) << at;
    EXPECT_EQ(slurp(ref + "/cracks.csv"), slurp(dir + "/cracks.csv")) << at;
    EXPECT_EQ(rockcut::ResultsReader(dir + "/results.h5").frames(), 2u) << at;
  }
}

// Item 10: a fresh run into a finished run's folder invalidates the old summary before it
// starts (a failure leaves no complete summary beside the new files); ENOSPC on a
// checkpoint keeps results.h5.partial and the last checkpoint, and --resume keeps every
// frame; an unstable run keeps its history, cracks and results up to the stop and says
// why in summary.json, exit 3.
TEST(Faults, FailedRunsLeaveAFolderThatSaysSo) {
  const std::string w = work_dir("failed");
  const std::string ref = w + "/ref";
  ASSERT_EQ(sh(tiny_cut(ref)).rc, 0);
  // A finished folder, then a fresh run into it that fails late.
  const std::string old = w + "/old";
  ASSERT_EQ(sh(tiny_cut(old)).rc, 0);
  Result r = sh("ROCKCUT_FAIL_WRITE=history.csv " + tiny_cut(old));
  expect_clean_failure(r, old, "a fresh run over a finished one");
  EXPECT_FALSE(fs::exists(old + "/summary.json")) << "the old run's summary stayed";
  // A full disk on the second checkpoint: the partial results and the first checkpoint
  // stay, and the resume continues the results file.
  const std::string ck = w + "/ck";
  r = sh("ROCKCUT_FAIL_WRITE=checkpoint.bin@6 " + tiny_cut(ck));
  expect_clean_failure(r, ck, "ENOSPC on a checkpoint");
  ASSERT_TRUE(fs::exists(ck + "/results.h5.partial")) << "the run deleted its partial results";
  EXPECT_EQ(rockcut::ResultsReader(ck + "/results.h5.partial").frames(), 1u);
  r = sh(tiny_cut(ck, "--resume"));
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_EQ(r.err.find("started anew"), std::string::npos) << r.err;
  EXPECT_EQ(rockcut::ResultsReader(ck + "/results.h5").frames(), 2u);
  EXPECT_EQ(slurp(ref + "/cracks.csv"), slurp(ck + "/cracks.csv"));
  // Unstable at about 0.15 mm: the guard's overlap limit is set below what the cut of
  // seed 2 reaches (the default seed's stays under the key's lowest limit, 1 %).
  const std::string ref2 = w + "/ref2", un = w + "/unstable";
  ASSERT_EQ(sh(tiny_cut(ref2, "--set seed=2")).rc, 0);
  r = sh(tiny_cut(un, "--set seed=2 --set sim.guard_overlap=0.02"));
  EXPECT_EQ(r.rc, 3) << r.err;
  ASSERT_TRUE(fs::exists(un + "/summary.json"));
  const nlohmann::json j = summary(un);
  EXPECT_EQ(j.at("status"), "unstable");
  EXPECT_NE(j.at("unstable").get<std::string>().find("overlap"), std::string::npos);
  EXPECT_GT(j.at("stopped_at_penetration_mm").get<double>(), 0.05);
  const std::string hist = slurp(un + "/history.csv"), cracks = slurp(un + "/cracks.csv");
  EXPECT_GT(std::count(hist.begin(), hist.end(), '\n'), 5);
  EXPECT_GT(std::count(cracks.begin(), cracks.end(), '\n'), 2);
  // Its cracks are the uninterrupted run's up to the stop.
  EXPECT_EQ(slurp(ref2 + "/cracks.csv").substr(0, cracks.size()), cracks);
  EXPECT_EQ(rockcut::ResultsReader(un + "/results.h5").frames(), 1u);
  EXPECT_NE(sh("'" + kBin + "' info '" + un + "'").out.find("status unstable"), std::string::npos);
}

// Item 11: `rockcut info DIR` reads a finished cut's summary (the scene is an object) and
// exits non-zero when it reports a damaged checkpoint.
TEST(Faults, InfoReadsAFinishedFolderAndFailsOnDamage) {
  const std::string w = work_dir("info");
  const std::string dir = w + "/run";
  ASSERT_EQ(sh(tiny_cut(dir)).rc, 0);
  Result r = sh("'" + kBin + "' info '" + dir + "'");
  EXPECT_EQ(r.rc, 0) << r.err;
  EXPECT_EQ(r.out.find("does not parse"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("summary.json: scene cut, status complete"), std::string::npos) << r.out;
  const std::string bytes = slurp(dir + "/checkpoint.bin");
  std::ofstream(dir + "/checkpoint.bin", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  r = sh("'" + kBin + "' info '" + dir + "'");
  EXPECT_NE(r.rc, 0);
  EXPECT_NE(r.out.find("DAMAGED"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find(dir), std::string::npos) << r.err;
}
