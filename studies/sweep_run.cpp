// rockcut: running a sweep's rows as child processes, a few at a time.
// fork + exec rather than threads: each run is a separate rockcut process with its
// own OpenMP pool and signal handling, exactly as a cluster job would run it.
#include "studies/sweep_run.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <thread>

#include "io/atomic_file.hpp"
#include "io/progress.hpp"
#include "io/signals.hpp"

namespace fs = std::filesystem;

namespace rockcut {

namespace {

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// Starts argv with stdout/stderr in dir/stdout.log and dir/stderr.log. The child gets
// its own process group (a terminal ^C reaches only the sweep, which forwards one
// SIGTERM: a second signal would make a cut skip its checkpoint) and dies with us.
pid_t spawn_child(const std::vector<std::string>& argv, const std::string& dir) {
  fs::create_directories(dir);
  const std::string out = dir + "/stdout.log", err = dir + "/stderr.log";
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error(std::string("sweep: fork failed: ") + std::strerror(errno));
  if (pid == 0) {
    // Only async-signal-safe calls between fork and exec.
    setpgid(0, 0);
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != parent) _exit(126);
    const int fo = open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int fe = open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fo < 0 || fe < 0) _exit(125);
    dup2(fo, 1);
    dup2(fe, 2);
    close(fo);
    close(fe);
    execv(args[0], args.data());
    _exit(127);
  }
  return pid;
}

std::vector<std::string> last_lines(const std::string& path, int n) {
  std::ifstream in(path);
  std::deque<std::string> keep;
  std::string line;
  while (std::getline(in, line)) {
    keep.push_back(line);
    if (static_cast<int>(keep.size()) > n) keep.pop_front();
  }
  return {keep.begin(), keep.end()};
}

void write_error_log(const std::string& dir, const std::vector<std::string>& argv, int code,
                     int tail) {
  std::string s = "command:";
  for (const std::string& a : argv) s += " " + shell_quote(a);
  s += "\nexit code: " + std::to_string(code);
  if (code > 128) s += " (signal " + std::to_string(code - 128) + ")";
  if (code == 127) s += " (the binary could not be executed)";
  s += "\n--- last lines of stderr.log ---\n";
  for (const std::string& l : last_lines(dir + "/stderr.log", tail)) s += l + "\n";
  write_file_atomic(dir + "/error.log", s);
}

// A fresh run must not meet a stale summary or checkpoint of another scene.
void clear_stale_outputs(const std::string& dir) {
  for (const char* f : {"summary.json", "checkpoint.bin", "checkpoint.prev.bin", "error.log"}) {
    std::error_code ec;
    fs::remove(fs::path(dir) / f, ec);
  }
}

struct Child {
  size_t row;
  pid_t pid;
  double t0;
  std::vector<std::string> argv;
};

class SweepRunner {
 public:
  SweepRunner(const SweepTable& t, const SweepOptions& o) : t_(t), o_(o) {
    res_.rows.resize(t.rows.size());
    tty_ = o.log && isatty(fileno(o.log));
  }

  SweepResult run(const std::vector<size_t>& order) {
    t_start_ = now_s();
    for (size_t r : order) {
      bool resumable = false;
      if (sweep_row_finished(t_.rows[r], o_, &resumable)) {
        res_.rows[r].status = RowStatus::kSkipped;
        ++res_.skipped;
      } else {
        queue_.push_back(r);
        resume_.push_back(resumable);
      }
    }
    total_ = order.size();
    loop();
    res_.seconds = now_s() - t_start_;
    if (o_.progress && o_.log) std::fprintf(o_.log, "%s\n", line().c_str()), std::fflush(o_.log);
    return res_;
  }

 private:
  void loop() {
    const int jobs = std::max(1, o_.jobs);
    bool stopping = false;
    while (!queue_.empty() || !running_.empty()) {
      if (stop_requested() && !stopping) {
        stopping = res_.stopped = true;
        for (const Child& c : running_) kill(c.pid, SIGTERM);
      }
      while (!stopping && static_cast<int>(running_.size()) < jobs && !queue_.empty()) launch();
      bool changed = reap(stopping);
      if (stopping && running_.empty()) break;
      if (changed || first_) show();
      first_ = false;
      std::this_thread::sleep_for(std::chrono::milliseconds(40));
    }
  }

  void launch() {
    const size_t r = queue_.front();
    const bool resume = resume_.front();
    queue_.pop_front();
    resume_.pop_front();
    const std::string dir = sweep_row_dir(o_, t_.rows[r]);
    if (!resume) clear_stale_outputs(dir);
    std::vector<std::string> argv = sweep_row_command(t_.rows[r], o_, resume);
    running_.push_back({r, spawn_child(argv, dir), now_s(), std::move(argv)});
    first_ = true;
  }

  bool reap(bool stopping) {
    bool changed = false;
    for (size_t k = 0; k < running_.size();) {
      int st = 0;
      const pid_t w = waitpid(running_[k].pid, &st, WNOHANG);
      if (w == 0) {
        ++k;
        continue;
      }
      const Child c = running_[k];
      running_.erase(running_.begin() + static_cast<long>(k));
      finish(c, w < 0 ? 1 : (WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st)), stopping);
      changed = true;
    }
    return changed;
  }

  void finish(const Child& c, int code, bool stopping) {
    RowOutcome& out = res_.rows[c.row];
    out.exit_code = code;
    out.seconds = now_s() - c.t0;
    const std::string dir = sweep_row_dir(o_, t_.rows[c.row]);
    if (code == 0) {
      out.status = RowStatus::kDone;
      ++res_.done;
      run_seconds_ += out.seconds;
      ++runs_timed_;
      return;
    }
    write_error_log(dir, c.argv, code, o_.error_tail_lines);
    if (stopping) {
      out.status = RowStatus::kInterrupted;
      ++res_.interrupted;
      return;
    }
    out.status = RowStatus::kFailed;
    ++res_.failed;
    run_seconds_ += out.seconds;
    ++runs_timed_;
    if (o_.log)
      std::fprintf(o_.log, "%ssweep: row %s failed (exit code %d); see %s/error.log\n",
                   tty_ ? "\r\33[K" : "", t_.rows[c.row].name.c_str(), code, dir.c_str());
  }

  std::string line() const {
    const double el = now_s() - t_start_;
    const size_t finished = res_.done + res_.skipped + res_.failed + res_.interrupted;
    std::string eta = "?";
    if (runs_timed_ > 0) {
      const double left = double(queue_.size() + running_.size()) * run_seconds_ / runs_timed_;
      eta = format_duration(left / std::max(1, o_.jobs));
    }
    char buf[256];
    std::snprintf(
        buf, sizeof buf,
        "sweep: %zu/%zu finished (%d run, %d skipped), %d failed, %zu running, %zu queued; "
        "%s elapsed, ETA %s",
        finished, total_, res_.done, res_.skipped, res_.failed, running_.size(), queue_.size(),
        format_duration(el).c_str(), eta.c_str());
    return buf;
  }

  void show() {
    if (!o_.progress || !o_.log) return;
    std::fprintf(o_.log, tty_ ? "\r\33[K%s" : "%s\n", line().c_str());
    std::fflush(o_.log);
  }

  const SweepTable& t_;
  const SweepOptions& o_;
  SweepResult res_;
  std::deque<size_t> queue_;
  std::deque<bool> resume_;
  std::vector<Child> running_;
  size_t total_ = 0;
  double t_start_ = 0, run_seconds_ = 0;
  int runs_timed_ = 0;
  bool tty_ = false, first_ = true;
};

}  // namespace

SweepResult run_sweep(const SweepTable& t, const SweepOptions& o, const std::vector<size_t>* only) {
  std::vector<size_t> order;
  if (only) {
    for (size_t r : *only)
      if (r >= t.rows.size())
        throw std::runtime_error(t.file + ": row index " + std::to_string(r) + " out of range");
    order = *only;
  } else {
    for (size_t r = 0; r < t.rows.size(); ++r) order.push_back(r);
  }
  check_sweep_rows(t, o);
  fs::create_directories(o.out_dir);
  install_stop_handlers();
  (void)sweep_binary(o);  // fail before forking if it cannot be found
  SweepRunner runner(t, o);
  return runner.run(order);
}

}  // namespace rockcut
