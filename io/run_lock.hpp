// rockcut: one run per output folder. A run holds an exclusive flock on DIR/rockcut.lock
// for its whole life; a second run or resume into the folder stops at once, naming the
// process that holds it. The kernel drops the lock when its holder dies, however it dies,
// so the lock of a killed run never blocks a resume.
#pragma once
#include <string>

namespace rockcut {

inline constexpr const char* kRunLockFile = "rockcut.lock";

class RunLock {
 public:
  // Creates dir if missing and takes its lock, writing this process's pid into the lock
  // file; throws OutputError naming the folder and the holder's pid when another process
  // holds it.
  explicit RunLock(const std::string& dir);
  ~RunLock();  // releases the lock (the file stays: removing it would race a newcomer)
  RunLock(const RunLock&) = delete;
  RunLock& operator=(const RunLock&) = delete;

 private:
  int fd_ = -1;
};

// Who holds dir's lock, for `rockcut info`: held is false when no process holds it (no
// file, or the lock of a finished or killed run); pid is what the file records (0: none).
struct RunLockState {
  bool held = false;
  long pid = 0;
};
RunLockState run_lock_state(const std::string& dir);

}  // namespace rockcut
