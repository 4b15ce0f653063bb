// rockcut: atomic files (refused targets, injected faults, stale temps), the folder lock,
// the progress reporter and the stop-signal flag.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "io/atomic_file.hpp"
#include "io/progress.hpp"
#include "io/provenance.hpp"
#include "io/run_lock.hpp"
#include "io/signals.hpp"
#include "tests/support/files.hpp"

using namespace rockcut;

namespace {

std::string fresh(const std::string& name) { return fixture::fresh_path("rockcut_atomic_", name); }

using rockcut::fixture::slurp;

bool exists(const std::string& p) { return std::ifstream(p).good(); }

}  // namespace

TEST(AtomicFile, WriteReplacesWholeFile) {
  std::string p = fresh("a.txt");
  write_file_atomic(p, "first version, long");
  write_file_atomic(p, "second");
  EXPECT_EQ(slurp(p), "second");
  EXPECT_FALSE(exists(p + ".tmp." + std::to_string(getpid())));
}

TEST(AtomicFile, UncommittedTempIsRemovedAndOldFileKept) {
  std::string p = fresh("b.txt");
  write_file_atomic(p, "complete");
  {
    AtomicFile f(p);
    std::ofstream(f.temp_path()) << "half writ";
    EXPECT_TRUE(exists(f.temp_path()));
    EXPECT_EQ(slurp(p), "complete");
  }  // a writer that failed: no commit
  EXPECT_EQ(slurp(p), "complete");
  EXPECT_FALSE(exists(p + ".tmp." + std::to_string(getpid())));
}

TEST(AtomicFile, CommitRenamesAndRefusesTwice) {
  std::string p = fresh("c.txt");
  AtomicFile f(p);
  std::ofstream(f.temp_path()) << "library output";
  f.commit();
  EXPECT_EQ(slurp(p), "library output");
  EXPECT_THROW(f.commit(), std::runtime_error);
}

TEST(AtomicFile, ErrorsNameThePath) {
  try {
    write_file_atomic("/nonexistent-dir-rockcut/x.txt", "x");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-dir-rockcut/x.txt"), std::string::npos);
  }
}

TEST(AtomicFile, RefusesTargetsThatAreNotRegularFiles) {
  const std::string dir = fresh("targets");
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir + "/folder");
  ASSERT_EQ(mkfifo((dir + "/fifo").c_str(), 0644), 0);
  for (const std::string& t : {dir + "/folder", dir + "/fifo"}) {
    try {
      write_file_atomic(t, "x");
      ADD_FAILURE() << t << " was written";
    } catch (const OutputError& e) {
      EXPECT_NE(std::string(e.what()).find("'" + t + "'"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("not a regular file"), std::string::npos) << e.what();
    }
    struct stat st;
    ASSERT_EQ(stat(t.c_str(), &st), 0);
    EXPECT_FALSE(S_ISREG(st.st_mode)) << t << " was replaced";
    EXPECT_FALSE(exists(t + ".tmp." + std::to_string(getpid())));
  }
  // A link to a regular file is fine (the link is replaced, as rename does).
  write_file_atomic(dir + "/real", "a");
  std::filesystem::create_symlink(dir + "/real", dir + "/link");
  EXPECT_NO_THROW(write_file_atomic(dir + "/link", "b"));
}

TEST(AtomicFile, InjectedFaultFailsTheNthWriteAndKeepsTheOldFile) {
  const std::string p = fresh("inject.txt");
  write_file_atomic(p, "complete");
  const std::string name = p.substr(p.rfind('/') + 1);
  setenv("ROCKCUT_FAIL_WRITE", (name + "@2:EIO").c_str(), 1);
  EXPECT_NO_THROW(write_file_atomic(p, "first"));  // the first write of the name passes
  try {
    write_file_atomic(p, "second");
    ADD_FAILURE() << "the second write passed";
  } catch (const OutputError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot write '" + p + "'"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find(std::strerror(EIO)), std::string::npos) << e.what();
  }
  unsetenv("ROCKCUT_FAIL_WRITE");
  EXPECT_EQ(slurp(p), "first");
  EXPECT_FALSE(exists(p + ".tmp." + std::to_string(getpid())));
  EXPECT_EQ(injected_write_fault(p), 0);
}

TEST(AtomicFile, StaleTempsAreRemovedAndNothingElse) {
  const std::string dir = fresh("stale");
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  for (const char* n : {"cracks.csv.tmp.4242", "a.png.tmp.1", "keep.tmp", "keep.tmp.x",
                        "keep.tmp.12a", ".tmp.5", "keep.csv"})
    std::ofstream(dir + "/" + n) << "x";
  std::vector<std::string> removed = remove_stale_temps(dir);
  std::sort(removed.begin(), removed.end());
  EXPECT_EQ(removed, (std::vector<std::string>{"a.png.tmp.1", "cracks.csv.tmp.4242"}));
  for (const char* n : {"keep.tmp", "keep.tmp.x", "keep.tmp.12a", ".tmp.5", "keep.csv"})
    EXPECT_TRUE(exists(dir + "/" + n)) << n;
}

// remove_outputs removes the named files that exist, leaves the rest, and names a file
// it cannot remove (here a folder that is not empty) instead of going on.
TEST(AtomicFile, RemoveOutputsRemovesWhatIsThereAndNamesWhatItCannot) {
  const std::string dir = fresh("outputs");
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir + "/table.md");
  std::ofstream(dir + "/table.md/x") << "x";
  std::ofstream(dir + "/table.csv") << "x";
  std::ofstream(dir + "/keep.csv") << "x";
  remove_outputs(dir, {"table.csv", "table.json"});
  EXPECT_FALSE(exists(dir + "/table.csv"));
  EXPECT_TRUE(exists(dir + "/keep.csv"));
  try {
    remove_outputs(dir, {"table.md"});
    FAIL() << "a folder that is not empty was not refused";
  } catch (const OutputError& e) {
    EXPECT_NE(std::string(e.what()).find(dir + "/table.md"), std::string::npos) << e.what();
  }
}

TEST(RunLock, SecondLockIsRefusedNamingTheHolder) {
  const std::string dir = fresh("lock");
  std::filesystem::remove_all(dir);
  {
    const RunLock first(dir);
    EXPECT_TRUE(run_lock_state(dir).held);
    EXPECT_EQ(run_lock_state(dir).pid, long(getpid()));
    try {
      const RunLock second(dir);
      ADD_FAILURE() << "two locks on one folder";
    } catch (const OutputError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find("'" + dir + "' is in use"), std::string::npos) << m;
      EXPECT_NE(m.find("pid " + std::to_string(getpid())), std::string::npos) << m;
    }
  }
  EXPECT_FALSE(run_lock_state(dir).held);
  EXPECT_NO_THROW(RunLock again(dir));
}

TEST(RunLock, LockOfAKilledProcessDoesNotBlock) {
  const std::string dir = fresh("killed_lock");
  std::filesystem::remove_all(dir);
  int ready[2];
  ASSERT_EQ(pipe(ready), 0);
  const pid_t child = fork();
  if (child == 0) {
    const RunLock held(dir);
    const char c = 1;
    if (write(ready[1], &c, 1) != 1) _exit(1);
    pause();  // until killed
    _exit(0);
  }
  char c = 0;
  ASSERT_EQ(read(ready[0], &c, 1), 1);
  EXPECT_THROW(RunLock busy(dir), OutputError);
  EXPECT_EQ(run_lock_state(dir).pid, long(child));
  kill(child, SIGKILL);
  int st = 0;
  waitpid(child, &st, 0);
  EXPECT_FALSE(run_lock_state(dir).held);
  EXPECT_NO_THROW(RunLock resumed(dir));
  close(ready[0]);
  close(ready[1]);
}

TEST(Provenance, HasEveryKey) {
  nlohmann::json p = provenance();
  for (const char* k :
       {"program", "version", "git_hash", "build_type", "compiler", "host", "date_utc"}) {
    ASSERT_TRUE(p.contains(k)) << k;
    EXPECT_FALSE(p[k].get<std::string>().empty()) << k;
  }
  EXPECT_EQ(p["date_utc"].get<std::string>().size(), 20u);  // 2024-05-01T12:00:00Z
}

namespace {

// A progress reporter writing into a temp file, with a clock the test moves.
struct ProgressRig {
  double now = 0;
  std::FILE* out = std::tmpfile();
  ~ProgressRig() { std::fclose(out); }
  ProgressOptions opt(ProgressMode mode) {
    ProgressOptions o;
    o.mode = mode;
    o.out = out;
    o.check_every = 10;
    o.clock = [this] { return now; };
    return o;
  }
  std::string text() {
    std::fflush(out);
    std::rewind(out);
    std::string s;
    char buf[512];
    size_t n;
    while ((n = std::fread(buf, 1, sizeof buf, out)) > 0) s.append(buf, n);
    return s;
  }
};

}  // namespace

TEST(Progress, PlainLinesEveryTenSeconds) {
  ProgressRig rig;
  Progress p("penetration", "mm", rig.opt(ProgressMode::kPlain));
  // 100 s of simulated wall time, one call per step, 100 steps per second.
  for (int64_t step = 1; step <= 10000; ++step) {
    rig.now = step * 0.01;
    p.update(step, step * 1e-3, step / 100, step / 10000.0);
  }
  p.finish(10000, 10.0, 100);
  std::string s = rig.text();
  EXPECT_GE(p.lines_printed(), 9);
  EXPECT_LE(p.lines_printed(), 11);
  EXPECT_EQ(s.find('\r'), std::string::npos);
  EXPECT_NE(s.find("penetration"), std::string::npos);
  EXPECT_NE(s.find("100 steps/s"), std::string::npos) << s;
  EXPECT_NE(s.find("ETA"), std::string::npos);
  EXPECT_NE(s.find("done in 1m40s"), std::string::npos) << s;
}

TEST(Progress, TerminalRedrawsAtMostFourTimesASecond) {
  ProgressRig rig;
  Progress p("strain", "%", rig.opt(ProgressMode::kTerminal));
  for (int64_t step = 1; step <= 10000; ++step) {
    rig.now = step * 1e-3;  // 10 s in total
    p.update(step, 0.1, 0, step / 10000.0);
  }
  EXPECT_GE(p.lines_printed(), 35);
  EXPECT_LE(p.lines_printed(), 41);
  std::string s = rig.text();
  EXPECT_NE(s.find('\r'), std::string::npos);
  EXPECT_EQ(s.find('\n'), std::string::npos);  // one live line until finish
  p.finish(10000, 0.1, 0);
  EXPECT_EQ(rig.text().back(), '\n');
}

TEST(Progress, QuietPrintsNothing) {
  ProgressRig rig;
  Progress p("x", "", rig.opt(ProgressMode::kQuiet));
  for (int64_t step = 1; step <= 1000; ++step) {
    rig.now = step;
    p.update(step, 0, 0, 0.5);
  }
  p.finish(1000, 0, 0);
  EXPECT_TRUE(rig.text().empty());
}

TEST(Progress, FormatsDurations) {
  EXPECT_EQ(format_duration(12.4), "12s");
  EXPECT_EQ(format_duration(185), "3m05s");
  EXPECT_EQ(format_duration(3720), "1h02m");
  EXPECT_EQ(format_duration(-1), "?");
}

TEST(Signals, SigtermSetsTheFlag) {
  install_stop_handlers();
  clear_stop_request();
  EXPECT_FALSE(stop_requested());
  std::raise(SIGTERM);
  EXPECT_TRUE(stop_requested());
  EXPECT_EQ(stop_signal(), SIGTERM);
  clear_stop_request();
  std::raise(SIGINT);
  EXPECT_EQ(stop_signal(), SIGINT);
  clear_stop_request();
  EXPECT_FALSE(stop_requested());
}
