// rockcut: the child-process helper: no shell between the caller and the program, output
// to files, the end reported as an exit code or a signal, a stop passed on as SIGTERM.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <thread>

#include "io/child_process.hpp"
#include "io/signals.hpp"
#include "tests/support/files.hpp"

using namespace rockcut;

namespace {

std::string fresh(const std::string& name) { return fixture::fresh_path("rockcut_child_", name); }

using rockcut::fixture::slurp;

const std::string kSh = "/bin/sh";

}  // namespace

TEST(ChildProcess, ArgumentsReachTheProgramVerbatim) {
  // A shell would split, expand and run these; exec hands them over as they are.
  const std::string out = fresh("echo.txt");
  const ChildExit e =
      run_child({"/bin/echo", "a b", "$(id)", "; rm -rf x", "'q'", "*"}, {out, "", true});
  EXPECT_TRUE(e.ok()) << e.describe();
  EXPECT_EQ(slurp(out), "a b $(id) ; rm -rf x 'q' *\n");
}

TEST(ChildProcess, StdoutAndStderrGoToTheirFiles) {
  const std::string out = fresh("out.txt"), err = fresh("err.txt"), both = fresh("both.txt");
  EXPECT_TRUE(run_child({kSh, "-c", "echo to-out; echo to-err >&2"}, {out, err, true}).ok());
  EXPECT_EQ(slurp(out), "to-out\n");
  EXPECT_EQ(slurp(err), "to-err\n");
  EXPECT_TRUE(
      run_child({kSh, "-c", "echo one; echo two >&2; echo three"}, {both, both, true}).ok());
  EXPECT_EQ(slurp(both), "one\ntwo\nthree\n");
}

TEST(ChildProcess, ExitCodeAndSignalAreReported) {
  const ChildExit code = run_child({kSh, "-c", "exit 3"});
  EXPECT_FALSE(code.signaled);
  EXPECT_EQ(code.code, 3);
  EXPECT_EQ(code.status(), 3);
  EXPECT_FALSE(code.ok());
  EXPECT_EQ(code.describe(), "exit code 3");
  const ChildExit sig = run_child({kSh, "-c", "kill -KILL $$"});
  EXPECT_TRUE(sig.signaled);
  EXPECT_EQ(sig.code, SIGKILL);
  EXPECT_EQ(sig.status(), 128 + SIGKILL);
  EXPECT_NE(sig.describe().find("killed by signal 9"), std::string::npos) << sig.describe();
}

TEST(ChildProcess, FailuresToStartNameTheProgramOrTheFile) {
  try {
    ChildProcess c({"/nonexistent/rockcut-x", "run"});
    FAIL() << "started a program that does not exist";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/rockcut-x"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("No such file"), std::string::npos) << e.what();
  }
  const std::string bad = fresh("no-such-dir") + "/out.txt";
  try {
    ChildProcess c({"/bin/true"}, {bad, "", true});
    FAIL() << "started with a log file that cannot be opened";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
  }
  EXPECT_THROW(ChildProcess({}), std::runtime_error);
}

TEST(ChildProcess, PollWaitAndSignal) {
  ChildProcess c({"/bin/sleep", "30"});
  EXPECT_FALSE(c.poll().has_value());
  EXPECT_EQ(getpgid(c.pid()), c.pid());  // a process group of its own
  c.signal(SIGTERM);
  const ChildExit e = c.wait();
  EXPECT_TRUE(e.signaled);
  EXPECT_EQ(e.code, SIGTERM);
  ASSERT_TRUE(c.poll().has_value());
  EXPECT_EQ(c.poll()->code, SIGTERM);
}

TEST(ChildProcess, DestroyingARunningChildEndsIt) {
  pid_t pid;
  {
    ChildProcess c({"/bin/sleep", "30"});
    pid = c.pid();
  }
  EXPECT_EQ(kill(pid, 0), -1);  // gone and reaped, not a zombie
}

TEST(ChildProcess, AStopIsPassedOnAsOneSigterm) {
  // The child counts the SIGTERMs it gets and exits 40 + count once it has one (or after
  // 5 s without), after a moment in which a second would show. This process is sent
  // SIGTERM while it waits.
  clear_stop_request();
  install_stop_handlers();
  const std::string out = fresh("stop.txt");
  std::thread sender([] {
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    kill(getpid(), SIGTERM);
  });
  const ChildExit e =
      run_child({kSh, "-c",
                 "n=0; i=0; trap 'n=$((n+1))' TERM; "
                 "while [ $n -eq 0 ] && [ $i -lt 100 ]; do sleep 0.05; i=$((i+1)); done; "
                 "sleep 0.3; echo got $n; exit $((40 + n))"},
                {out, "", true});
  sender.join();
  EXPECT_TRUE(stop_requested());  // left for the caller, which should stop too
  EXPECT_EQ(stop_signal(), SIGTERM);
  clear_stop_request();
  EXPECT_FALSE(e.signaled) << e.describe();
  EXPECT_EQ(e.code, 41) << slurp(out);
}

TEST(ChildProcess, SelfExecutableIsThisTest) {
  const std::string self = self_executable();
  EXPECT_NE(self.find("test_child_process"), std::string::npos) << self;
}
