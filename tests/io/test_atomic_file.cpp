// rockcut: atomic files, the progress reporter and the stop-signal flag.
#include <gtest/gtest.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "io/atomic_file.hpp"
#include "io/progress.hpp"
#include "io/provenance.hpp"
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
