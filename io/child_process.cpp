// rockcut: running a child process (see child_process.hpp).
#include "io/child_process.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <thread>

#include "io/signals.hpp"

namespace rockcut {

namespace {

int open_log(const std::string& path) {
  const int fd = open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0)
    throw std::runtime_error("cannot open " + path +
                             " for a child's output: " + std::strerror(errno));
  return fd;
}

void close_fd(int& fd) {
  if (fd >= 0) close(fd);
  fd = -1;
}

// The log files, opened here so that a failure names the file; -1 keeps ours.
struct Logs {
  int out = -1, err = -1;
  Logs(const ChildOptions& o) {
    try {
      if (!o.stdout_file.empty()) out = open_log(o.stdout_file);
      if (!o.stderr_file.empty() && o.stderr_file == o.stdout_file) {
        err = fcntl(out, F_DUPFD_CLOEXEC, 0);
        if (err < 0)
          throw std::runtime_error("cannot share " + o.stdout_file + ": " + std::strerror(errno));
      } else if (!o.stderr_file.empty()) {
        err = open_log(o.stderr_file);
      }
    } catch (...) {
      close_fd(out);
      throw;
    }
  }
  ~Logs() {
    close_fd(out);
    close_fd(err);
  }
};

// In the child: only async-signal-safe calls until exec. An exec failure is written to
// the pipe as errno, so that the parent can name it.
[[noreturn]] void exec_child(char* const* args, const ChildOptions& o, const Logs& logs,
                             pid_t parent, int err_pipe) {
  if (o.own_process_group) setpgid(0, 0);
  prctl(PR_SET_PDEATHSIG, SIGTERM);
  if (getppid() != parent) _exit(126);  // the parent died before prctl took effect
  if (logs.out >= 0) dup2(logs.out, 1);
  if (logs.err >= 0) dup2(logs.err, 2);
  execv(args[0], args);
  const int e = errno;
  ssize_t n;
  do n = write(err_pipe, &e, sizeof e);
  while (n < 0 && errno == EINTR);
  _exit(127);
}

ChildExit decode(int st) {
  ChildExit e;
  e.signaled = WIFSIGNALED(st);
  e.code = e.signaled ? WTERMSIG(st) : WEXITSTATUS(st);
  return e;
}

}  // namespace

std::string ChildExit::describe() const {
  if (!signaled) return "exit code " + std::to_string(code);
  const char* name = strsignal(code);
  return "killed by signal " + std::to_string(code) + (name ? std::string(" (") + name + ")" : "");
}

ChildProcess::ChildProcess(const std::vector<std::string>& argv, const ChildOptions& o) {
  if (argv.empty()) throw std::runtime_error("child process: no program given");
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const Logs logs(o);
  int p[2];
  if (pipe2(p, O_CLOEXEC) != 0)
    throw std::runtime_error(std::string("child process: pipe failed: ") + std::strerror(errno));
  std::fflush(nullptr);  // nothing buffered here is written twice or out of order
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid == 0) exec_child(args.data(), o, logs, parent, p[1]);
  const int fork_errno = errno;
  close(p[1]);
  if (pid < 0) {
    close(p[0]);
    throw std::runtime_error("cannot start " + argv[0] +
                             ": fork failed: " + std::strerror(fork_errno));
  }
  pid_ = pid;
  int exec_errno = 0;
  ssize_t n;
  do n = read(p[0], &exec_errno, sizeof exec_errno);
  while (n < 0 && errno == EINTR);
  close(p[0]);
  if (n == static_cast<ssize_t>(sizeof exec_errno)) {
    wait();
    pid_ = -1;
    throw std::runtime_error("cannot execute " + argv[0] + ": " + std::strerror(exec_errno));
  }
}

ChildProcess::ChildProcess(ChildProcess&& o) noexcept : pid_(o.pid_), exit_(o.exit_) {
  o.pid_ = -1;
}

ChildProcess& ChildProcess::operator=(ChildProcess&& o) noexcept {
  if (this != &o) {
    end();
    pid_ = o.pid_;
    exit_ = o.exit_;
    o.pid_ = -1;
  }
  return *this;
}

ChildProcess::~ChildProcess() { end(); }

void ChildProcess::end() {
  if (pid_ <= 0 || exit_) return;
  kill(pid_, SIGTERM);
  int st = 0;
  while (waitpid(pid_, &st, 0) < 0 && errno == EINTR) {
  }
  pid_ = -1;
}

std::optional<ChildExit> ChildProcess::poll() {
  if (exit_ || pid_ <= 0) return exit_;
  int st = 0;
  pid_t w;
  do w = waitpid(pid_, &st, WNOHANG);
  while (w < 0 && errno == EINTR);
  if (w < 0)
    throw std::runtime_error("waiting for child " + std::to_string(pid_) +
                             " failed: " + std::strerror(errno));
  if (w == pid_) exit_ = decode(st);
  return exit_;
}

ChildExit ChildProcess::wait() {
  if (exit_) return *exit_;
  int st = 0;
  pid_t w;
  do w = waitpid(pid_, &st, 0);
  while (w < 0 && errno == EINTR);
  if (w < 0)
    throw std::runtime_error("waiting for child " + std::to_string(pid_) +
                             " failed: " + std::strerror(errno));
  exit_ = decode(st);
  return *exit_;
}

void ChildProcess::signal(int sig) {
  if (pid_ > 0 && !exit_) kill(pid_, sig);
}

ChildExit run_child(const std::vector<std::string>& argv, const ChildOptions& o) {
  install_stop_handlers();
  ChildProcess c(argv, o);
  // In a process group of its own the child does not see a terminal's ^C: pass it on.
  bool forwarded = !o.own_process_group;
  for (;;) {
    if (const auto e = c.poll()) return *e;
    if (!forwarded && stop_requested()) {
      c.signal(SIGTERM);
      forwarded = true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

std::string self_executable() {
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec)
    throw std::runtime_error("cannot find this program's path (/proc/self/exe): " + ec.message());
  return self.string();
}

}  // namespace rockcut
