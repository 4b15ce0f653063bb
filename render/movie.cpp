// rockcut: ffmpeg pipe. posix_spawn rather than popen: no shell quoting of paths,
// and the child's pid for an honest exit status.
#include "render/movie.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <vector>

extern char** environ;

namespace rockcut::render {

std::string find_executable(const std::string& name) {
  if (name.empty()) return "";
  if (name.find('/') != std::string::npos) return access(name.c_str(), X_OK) == 0 ? name : "";
  const char* path = std::getenv("PATH");
  std::stringstream ss(path ? path : "/usr/bin:/bin");
  std::string dir;
  while (std::getline(ss, dir, ':')) {
    const std::string p = (dir.empty() ? "." : dir) + "/" + name;
    struct stat st;
    if (stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode) && access(p.c_str(), X_OK) == 0) return p;
  }
  return "";
}

namespace {

std::string tail_of(const std::string& file) {
  std::ifstream in(file);
  std::string all((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return all.size() > 400 ? all.substr(all.size() - 400) : all;
}

// Writes all bytes to a pipe; SIGPIPE is blocked on this thread so a dead reader
// gives EPIPE, and the pending signal is consumed.
bool write_all(int fd, const uint8_t* p, size_t n) {
  sigset_t pipe_set, old;
  sigemptyset(&pipe_set);
  sigaddset(&pipe_set, SIGPIPE);
  pthread_sigmask(SIG_BLOCK, &pipe_set, &old);
  bool ok = true;
  while (n > 0) {
    const ssize_t k = write(fd, p, n);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) {
      ok = false;
      break;
    }
    p += k;
    n -= size_t(k);
  }
  if (!ok) {
    const timespec zero{0, 0};
    sigtimedwait(&pipe_set, nullptr, &zero);
  }
  pthread_sigmask(SIG_SETMASK, &old, nullptr);
  return ok;
}

}  // namespace

MovieWriter::MovieWriter(const std::string& path, int w, int h, const MovieOptions& o)
    : path_(path), log_(path + ".ffmpeg.log"), out_(path), w_(w), h_(h), opt_(o) {
  if (w <= 0 || h <= 0) throw std::runtime_error("MovieWriter: bad frame size for '" + path + "'");
  if (o.fps <= 0)
    throw std::runtime_error("MovieWriter: fps must be > 0, got " + std::to_string(o.fps));
  const std::string exe = find_executable(o.ffmpeg);
  if (exe.empty()) {
    const size_t dot = path.find_last_of('.'), slash = path.find_last_of('/');
    folder_ = (dot != std::string::npos && (slash == std::string::npos || dot > slash))
                  ? path.substr(0, dot) + "_frames"
                  : path + "_frames";
    if (mkdir(folder_.c_str(), 0755) != 0 && errno != EEXIST)
      throw std::runtime_error("MovieWriter: ffmpeg '" + o.ffmpeg +
                               "' not found and cannot create '" + folder_ +
                               "': " + std::strerror(errno));
    status_.message = "ffmpeg executable '" + o.ffmpeg + "' not found; writing frames as PNG to " +
                      folder_ + "/frame_NNNNNN.png instead of " + path;
    std::cerr << "rockcut: " << status_.message << "\n";
    return;
  }
  int fds[2];
  if (pipe2(fds, O_CLOEXEC) != 0) throw std::runtime_error("MovieWriter: pipe failed");
  const std::string size = std::to_string(w) + "x" + std::to_string(h);
  // Rows arrive top first (the renderer reads them so): no vflip. The pad makes
  // odd sizes even, which yuv420p needs.
  std::vector<std::string> args = {exe,
                                   "-y",
                                   "-loglevel",
                                   "error",
                                   "-f",
                                   "rawvideo",
                                   "-pix_fmt",
                                   "rgba",
                                   "-s",
                                   size,
                                   "-r",
                                   std::to_string(o.fps),
                                   "-i",
                                   "-",
                                   "-vf",
                                   "pad=ceil(iw/2)*2:ceil(ih/2)*2",
                                   "-c:v",
                                   "libx264",
                                   "-preset",
                                   "veryfast",
                                   "-pix_fmt",
                                   "yuv420p",
                                   "-crf",
                                   std::to_string(o.crf),
                                   "-f",
                                   "mp4",
                                   out_.temp_path()};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, fds[0], 0);
  posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 2, log_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid;
  const int rc = posix_spawn(&pid, exe.c_str(), &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  close(fds[0]);
  if (rc != 0) {
    close(fds[1]);
    throw std::runtime_error("MovieWriter: cannot start '" + exe + "': " + std::strerror(rc));
  }
  pid_ = pid;
  fd_ = fds[1];
}

MovieWriter::~MovieWriter() {
  if (!done_) abandon();
}

void MovieWriter::abandon() {
  if (done_) return;
  done_ = true;
  if (pid_ > 0) {
    close(fd_);
    kill(pid_, SIGKILL);
    int ws = 0;
    while (waitpid(pid_, &ws, 0) < 0 && errno == EINTR) {
    }
    std::remove(log_.c_str());
  }
  out_.abandon();
  status_.message = "movie '" + path_ + "' abandoned after " + std::to_string(frames_) + " frames";
}

void MovieWriter::add(const Image& img) {
  if (done_) throw std::runtime_error("MovieWriter::add after finish for '" + path_ + "'");
  if (img.width != w_ || img.height != h_)
    throw std::runtime_error("MovieWriter: frame " + std::to_string(img.width) + "x" +
                             std::to_string(img.height) + " differs from the movie's " +
                             std::to_string(w_) + "x" + std::to_string(h_));
  if (pid_ < 0) {
    char name[32];
    std::snprintf(name, sizeof name, "/frame_%06d.png", frames_);
    write_png(img, folder_ + name, opt_.png_level, true);
  } else if (!write_all(fd_, img.rgba.data(), img.rgba.size())) {
    throw std::runtime_error("MovieWriter: ffmpeg stopped reading for '" + path_ +
                             "': " + tail_of(log_));
  }
  ++frames_;
}

MovieStatus MovieWriter::finish() {
  if (done_) return status_;
  done_ = true;
  status_.frames = frames_;
  status_.used_ffmpeg = pid_ > 0;
  if (pid_ < 0) {
    status_.ok = true;
    status_.output = folder_;
    return status_;
  }
  close(fd_);
  int ws = 0;
  while (waitpid(pid_, &ws, 0) < 0 && errno == EINTR) {
  }
  const bool ok = WIFEXITED(ws) && WEXITSTATUS(ws) == 0 && frames_ > 0;
  std::string why = ok ? "" : frames_ == 0 ? "no frames" : tail_of(log_);
  bool committed = false;
  if (ok) {
    try {
      out_.commit();
      committed = true;
    } catch (const std::exception& e) {
      why = e.what();
    }
  }
  if (committed) {
    std::remove(log_.c_str());
    status_.ok = true;
    status_.output = path_;
    status_.message = "wrote " + std::to_string(frames_) + " frames to " + path_;
  } else {
    out_.abandon();
    status_.message =
        "ffmpeg failed for '" + path_ + "' after " + std::to_string(frames_) + " frames: " + why;
  }
  return status_;
}

}  // namespace rockcut::render
