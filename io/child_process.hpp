// rockcut: running another program (usually rockcut itself) as a child process:
// fork + exec of an argument vector, never a shell, so no argument is ever parsed or
// expanded; stdout and stderr to files; the end reported as an exit code or a signal.
#pragma once
#include <sys/types.h>

#include <optional>
#include <string>
#include <vector>

namespace rockcut {

struct ChildOptions {
  std::string stdout_file;  // "" keeps this process's stdout
  std::string stderr_file;  // "" keeps this process's stderr; equal to stdout_file: one log
  // The child leads a process group of its own, so that a terminal's ^C reaches only
  // this process, which passes one SIGTERM on (a second signal would make a cut skip
  // its checkpoint). The child is sent SIGTERM when this process dies, in either case.
  bool own_process_group = true;
};

// How a child ended.
struct ChildExit {
  bool signaled = false;  // killed by a signal
  int code = 0;           // the exit status, or the signal number when signaled
  // As a shell reports it: the exit status, or 128 + the signal.
  int status() const { return signaled ? 128 + code : code; }
  bool ok() const { return !signaled && code == 0; }
  // "exit code 3", "killed by signal 9 (Killed)".
  std::string describe() const;
};

// One running child. Starting throws, naming the program or the log file, when the log
// files cannot be opened, fork fails or the program cannot be executed.
class ChildProcess {
 public:
  ChildProcess(const std::vector<std::string>& argv, const ChildOptions& o = {});
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;
  ChildProcess(ChildProcess&& o) noexcept;
  // A child still running (here, or in the one assigned over) is sent SIGTERM and
  // waited for: none is left behind.
  ChildProcess& operator=(ChildProcess&& o) noexcept;
  ~ChildProcess();

  pid_t pid() const { return pid_; }
  // The end, if it has come (does not block).
  std::optional<ChildExit> poll();
  // Blocks until the child ends.
  ChildExit wait();
  // Sends sig if the child is still running.
  void signal(int sig);

 private:
  void end();
  pid_t pid_ = -1;
  std::optional<ChildExit> exit_;
};

// Runs argv to its end. With io/signals' stop handlers installed (installed here),
// a SIGINT or SIGTERM to this process is passed on to the child as one SIGTERM and
// then left pending for the caller (stop_requested()), which should stop too.
ChildExit run_child(const std::vector<std::string>& argv, const ChildOptions& o = {});

// The path of this process's executable (/proc/self/exe resolved); throws if unknown.
std::string self_executable();

}  // namespace rockcut
