// rockcut: one run per output folder (flock on DIR/rockcut.lock).
#include "io/run_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <thread>

#include "io/atomic_file.hpp"

namespace rockcut {

namespace {

std::string lock_path(const std::string& dir) { return dir + "/" + kRunLockFile; }

// The pid the holder wrote; it writes it just after taking the lock, so a reader that
// comes in between waits a moment for it.
long recorded_pid(int fd) {
  for (int tries = 0; tries < 20; ++tries) {
    char buf[64] = {};
    const ssize_t n = ::pread(fd, buf, sizeof buf - 1, 0);
    if (n > 0) {
      const long pid = std::strtol(buf + (std::strncmp(buf, "pid ", 4) == 0 ? 4 : 0), nullptr, 10);
      if (pid > 0) return pid;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return 0;
}

}  // namespace

RunLock::RunLock(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw OutputError("output folder '" + dir + "': cannot create: " + ec.message());
  const std::string path = lock_path(dir);
  refuse_non_regular_target(path);
  // O_CLOEXEC: a child (ffmpeg) must not inherit the lock and keep it past our death.
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0)
    throw OutputError("output folder '" + dir + "': cannot open its lock file '" + path +
                      "': " + std::strerror(errno));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    const long pid = err == EWOULDBLOCK ? recorded_pid(fd_) : 0;
    ::close(fd_);
    fd_ = -1;
    if (err != EWOULDBLOCK)
      throw OutputError("output folder '" + dir + "': cannot lock '" + path +
                        "': " + std::strerror(err));
    throw OutputError("output folder '" + dir + "' is in use by another rockcut run" +
                      (pid > 0 ? " (pid " + std::to_string(pid) + ")" : "") +
                      ": wait for it to finish, stop it, or give another --out");
  }
  const std::string text = "pid " + std::to_string(static_cast<long>(getpid())) + "\n";
  // The pid is for messages only: a failure to record it does not stop the run.
  if (::ftruncate(fd_, 0) == 0) {
    const ssize_t n = ::pwrite(fd_, text.data(), text.size(), 0);
    (void)n;
  }
}

RunLock::~RunLock() {
  if (fd_ >= 0) ::close(fd_);  // closing the last descriptor releases the flock
}

RunLockState run_lock_state(const std::string& dir) {
  RunLockState s;
  const int fd = ::open(lock_path(dir).c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return s;
  s.held = ::flock(fd, LOCK_SH | LOCK_NB) != 0 && errno == EWOULDBLOCK;
  s.pid = recorded_pid(fd);
  ::close(fd);
  return s;
}

}  // namespace rockcut
