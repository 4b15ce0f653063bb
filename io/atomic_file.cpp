// rockcut: files that appear complete or not at all (write a temp, fsync, rename).
#include "io/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace rockcut {

namespace {

std::string errno_text() { return std::strerror(errno); }

std::string temp_name(const std::string& path) {
  return path + ".tmp." + std::to_string(static_cast<long>(getpid()));
}

}  // namespace

void fsync_path(const std::string& path) {
  int fd = ::open(path.c_str(), O_RDONLY);
  if (fd < 0) throw std::runtime_error("cannot open '" + path + "' to sync: " + errno_text());
  int rc = ::fsync(fd);
  int err = errno;
  ::close(fd);
  if (rc != 0) throw std::runtime_error("fsync of '" + path + "' failed: " + std::strerror(err));
}

void fsync_parent_dir(const std::string& path) {
  size_t slash = path.rfind('/');
  std::string dir = slash == std::string::npos ? "." : (slash == 0 ? "/" : path.substr(0, slash));
  int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY);
  if (fd < 0) return;  // some file systems refuse directory handles; the rename still happened
  ::fsync(fd);
  ::close(fd);
}

void write_file_atomic(const std::string& path, const std::string& bytes) {
  AtomicFile f(path);
  write_file_synced(f.temp_path(), bytes);
  f.commit();
}

void write_file_synced(const std::string& path, const std::string& bytes) {
  int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) throw std::runtime_error("cannot create '" + path + "': " + errno_text());
  size_t done = 0;
  while (done < bytes.size()) {
    ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      int err = errno;
      ::close(fd);
      throw std::runtime_error("cannot write '" + path + "': " + std::strerror(err));
    }
    done += static_cast<size_t>(n);
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0)
    throw std::runtime_error("cannot sync '" + path + "': " + errno_text());
}

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)), temp_(temp_name(path_)) {
  if (path_.empty()) throw std::runtime_error("atomic file: empty path");
  std::remove(temp_.c_str());  // a stale temp of an earlier process with our pid
}

AtomicFile::AtomicFile(std::string path, std::string temp)
    : path_(std::move(path)), temp_(std::move(temp)) {
  if (path_.empty() || temp_.empty() || temp_ == path_)
    throw std::runtime_error("atomic file '" + path_ + "': bad temp name '" + temp_ + "'");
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

void AtomicFile::commit() {
  if (committed_)
    throw std::runtime_error("atomic file '" + path_ + "': committed twice or abandoned");
  fsync_path(temp_);
  if (std::rename(temp_.c_str(), path_.c_str()) != 0)
    throw std::runtime_error("cannot rename '" + temp_ + "' to '" + path_ + "': " + errno_text());
  committed_ = true;
  fsync_parent_dir(path_);
}

}  // namespace rockcut
