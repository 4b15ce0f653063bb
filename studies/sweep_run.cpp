// rockcut: running a sweep's rows as child processes, a few at a time.
// fork + exec rather than threads: each run is a separate rockcut process with its
// own OpenMP pool and signal handling, exactly as a cluster job would run it.
#include "studies/sweep_run.hpp"

#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <thread>

#include "io/atomic_file.hpp"
#include "io/child_process.hpp"
#include "io/progress.hpp"
#include "io/signals.hpp"

namespace fs = std::filesystem;

namespace rockcut {

namespace {

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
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

// `why` is how the child ended, or why it could not start.
void write_error_log(const std::string& dir, const std::vector<std::string>& argv, int code,
                     const std::string& why, int tail) {
  std::string s = "command:";
  for (const std::string& a : argv) s += " " + shell_quote(a);
  s += "\nexit code: " + std::to_string(code) + " (" + why + ")";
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

// The children run in process groups of their own (a terminal's ^C reaches only the
// sweep, which passes one SIGTERM on) and die with the sweep.
struct Child {
  size_t row;
  ChildProcess proc;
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
        for (Child& c : running_) c.proc.signal(SIGTERM);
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
    fs::create_directories(dir);
    try {
      ChildProcess proc(argv, {dir + "/stdout.log", dir + "/stderr.log", true});
      running_.push_back({r, std::move(proc), now_s(), std::move(argv)});
    } catch (const std::runtime_error& e) {
      // The row fails as a run that could not be executed would; the others go on.
      finish(r, argv, now_s(), 127, e.what(), false);
    }
    first_ = true;
  }

  bool reap(bool stopping) {
    bool changed = false;
    for (size_t k = 0; k < running_.size();) {
      const std::optional<ChildExit> e = running_[k].proc.poll();
      if (!e) {
        ++k;
        continue;
      }
      const Child c = std::move(running_[k]);
      running_.erase(running_.begin() + static_cast<long>(k));
      finish(c.row, c.argv, c.t0, e->status(), e->describe(), stopping);
      changed = true;
    }
    return changed;
  }

  void finish(size_t row, const std::vector<std::string>& argv, double t0, int code,
              const std::string& why, bool stopping) {
    RowOutcome& out = res_.rows[row];
    out.exit_code = code;
    out.seconds = now_s() - t0;
    const std::string dir = sweep_row_dir(o_, t_.rows[row]);
    if (code == 0) {
      out.status = RowStatus::kDone;
      ++res_.done;
      run_seconds_ += out.seconds;
      ++runs_timed_;
      return;
    }
    write_error_log(dir, argv, code, why, o_.error_tail_lines);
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
      std::fprintf(o_.log, "%ssweep: row %s failed (%s); see %s/error.log\n", tty_ ? "\r\33[K" : "",
                   t_.rows[row].name.c_str(), why.c_str(), dir.c_str());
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
        "sweep: %zu/%zu finished (%d run, %d skipped), %d failed, %d interrupted, %zu running, "
        "%zu queued; %s elapsed, ETA %s",
        finished, total_, res_.done, res_.skipped, res_.failed, res_.interrupted, running_.size(),
        queue_.size(), format_duration(el).c_str(), eta.c_str());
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
