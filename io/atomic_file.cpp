// rockcut: files that appear complete or not at all (write a temp, fsync, rename).
#include "io/atomic_file.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <mutex>
#include <thread>

namespace rockcut {

namespace {

std::string errno_text(int err) { return std::strerror(err); }

std::string temp_name(const std::string& path) {
  return path + ".tmp." + std::to_string(static_cast<long>(getpid()));
}

std::string base_name(const std::string& p) {
  const size_t s = p.rfind('/');
  return s == std::string::npos ? p : p.substr(s + 1);
}

const char* kind_of(mode_t m) {
  if (S_ISDIR(m)) return "a folder";
  if (S_ISCHR(m)) return "a character device";
  if (S_ISBLK(m)) return "a block device";
  if (S_ISFIFO(m)) return "a FIFO";
  if (S_ISSOCK(m)) return "a socket";
  return "something else";
}

// One fault of ROCKCUT_FAIL_WRITE: "checkpoint.bin@2:EIO" -> the file name, the write to
// fail (1-based) and what happens then.
constexpr int kKill = -1, kDelay = -2;
struct Fault {
  std::string name;
  long nth = 1;
  int err = ENOSPC;  // an errno, kKill or kDelay
};

Fault parse_fault(std::string s) {
  Fault f;
  const size_t colon = s.find(':');
  if (colon != std::string::npos) {
    const std::string e = s.substr(colon + 1);
    f.err = e == "EIO"      ? EIO
            : e == "EDQUOT" ? EDQUOT
            : e == "EFBIG"  ? EFBIG
            : e == "KILL"   ? kKill
            : e == "DELAY"  ? kDelay
                            : ENOSPC;
    s.resize(colon);
  }
  const size_t at = s.find('@');
  if (at != std::string::npos) {
    f.nth = std::atol(s.c_str() + at + 1);
    s.resize(at);
  }
  f.name = s;
  return f;
}

// The faults of a comma-separated list.
std::vector<Fault> parse_faults(const char* spec) {
  std::vector<Fault> out;
  std::string s = spec ? spec : "";
  for (size_t from = 0; from < s.size();) {
    const size_t comma = std::min(s.find(',', from), s.size());
    if (comma > from) out.push_back(parse_fault(s.substr(from, comma - from)));
    from = comma + 1;
  }
  return out;
}

}  // namespace

int injected_write_fault(const std::string& path) {
  static std::mutex mu;
  static std::map<std::string, long> seen;  // writes so far, per file name
  const std::string name = base_name(path);
  const std::vector<Fault> faults = parse_faults(std::getenv("ROCKCUT_FAIL_WRITE"));
  if (std::none_of(faults.begin(), faults.end(), [&](const Fault& f) { return f.name == name; }))
    return 0;
  long n = 0;
  {
    std::lock_guard<std::mutex> lock(mu);
    n = ++seen[name];
  }
  for (const Fault& f : faults) {
    if (f.name != name || f.nth != n) continue;
    if (f.err == kKill) ::kill(::getpid(), SIGKILL);  // a kill at this very point, temp made
    if (f.err == kDelay) {
      std::this_thread::sleep_for(std::chrono::milliseconds(500));  // a slow disk
      continue;
    }
    return f.err;
  }
  return 0;
}

void refuse_non_regular_target(const std::string& path) {
  struct stat st;
  if (::stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode))
    throw OutputError("'" + path + "' exists and is " + kind_of(st.st_mode) +
                      ", not a regular file: refusing to replace it with an output");
}

void fsync_path(const std::string& path) {
  int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw OutputError("cannot open '" + path + "' to sync: " + errno_text(errno));
  int rc = ::fsync(fd);
  int err = errno;
  ::close(fd);
  if (rc != 0) throw OutputError("fsync of '" + path + "' failed: " + errno_text(err));
}

void fsync_parent_dir(const std::string& path) {
  size_t slash = path.rfind('/');
  std::string dir = slash == std::string::npos ? "." : (slash == 0 ? "/" : path.substr(0, slash));
  int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;  // some file systems refuse directory handles; the rename still happened
  ::fsync(fd);
  ::close(fd);
}

void write_file_atomic(const std::string& path, const std::string& bytes) {
  AtomicFile f(path);
  write_file_synced(f.temp_path(), bytes, path);
  f.commit();
}

void write_file_synced(const std::string& path, const std::string& bytes,
                       const std::string& what_in) {
  const std::string& what = what_in.empty() ? path : what_in;
  const std::string via = what == path ? "" : " (through '" + path + "')";
  int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw OutputError("cannot create '" + what + "'" + via + ": " + errno_text(errno));
  auto fail = [&](const char* verb, int err) {
    ::close(fd);
    throw OutputError(std::string("cannot ") + verb + " '" + what + "'" + via + ": " +
                      errno_text(err));
  };
  if (const int err = injected_write_fault(what)) fail("write", err);
  size_t done = 0;
  while (done < bytes.size()) {
    ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) fail("write", errno);
    done += static_cast<size_t>(n);
  }
  if (::fsync(fd) != 0) fail("sync", errno);
  if (::close(fd) != 0)
    throw OutputError("cannot close '" + what + "'" + via + ": " + errno_text(errno));
}

std::vector<std::string> remove_stale_temps(const std::string& dir) {
  std::vector<std::string> removed;
  DIR* d = ::opendir(dir.c_str());
  if (!d) return removed;
  while (const dirent* e = ::readdir(d)) {
    const std::string n = e->d_name;
    const size_t at = n.rfind(".tmp.");
    if (at == std::string::npos || at == 0 || at + 5 >= n.size() ||
        n.find_first_not_of("0123456789", at + 5) != std::string::npos)
      continue;
    const std::string p = dir + "/" + n;
    struct stat st;
    if (::lstat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode) && std::remove(p.c_str()) == 0)
      removed.push_back(n);
  }
  ::closedir(d);
  return removed;
}

void remove_outputs(const std::string& dir, const std::vector<std::string>& names) {
  for (const std::string& n : names) {
    const std::string p = dir + "/" + n;
    if (std::remove(p.c_str()) != 0 && errno != ENOENT)
      throw OutputError(p + ": cannot remove the earlier output: " + std::strerror(errno));
  }
}

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)), temp_(temp_name(path_)) {
  if (path_.empty()) throw OutputError("atomic file: empty path");
  refuse_non_regular_target(path_);
  std::remove(temp_.c_str());  // a stale temp of an earlier process with our pid
}

AtomicFile::AtomicFile(std::string path, std::string temp)
    : path_(std::move(path)), temp_(std::move(temp)) {
  if (path_.empty() || temp_.empty() || temp_ == path_)
    throw OutputError("atomic file '" + path_ + "': bad temp name '" + temp_ + "'");
  refuse_non_regular_target(path_);
  refuse_non_regular_target(temp_);
}

AtomicFile::AtomicFile(AtomicFile&& o) noexcept
    : path_(std::move(o.path_)), temp_(std::move(o.temp_)), committed_(o.committed_) {
  o.committed_ = true;  // the moved-from object must not remove our temp
}

AtomicFile::~AtomicFile() { abandon(); }

void AtomicFile::abandon() {
  if (!committed_) std::remove(temp_.c_str());
  committed_ = true;
}

void AtomicFile::keep_temp() { committed_ = true; }

void AtomicFile::commit() {
  if (committed_) throw OutputError("atomic file '" + path_ + "': committed twice or abandoned");
  // Checked again: the target may have appeared (as a device, a folder) since.
  refuse_non_regular_target(path_);
  fsync_path(temp_);
  if (std::rename(temp_.c_str(), path_.c_str()) != 0)
    throw OutputError("cannot rename '" + temp_ + "' to '" + path_ + "': " + errno_text(errno));
  committed_ = true;
  fsync_parent_dir(path_);
}

}  // namespace rockcut
