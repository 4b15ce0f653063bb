// rockcut: a progress line on stderr, cheap enough to call every step.
#include "io/progress.hpp"

#include <unistd.h>

#include <chrono>
#include <cmath>

namespace rockcut {

std::string format_duration(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  long t = static_cast<long>(std::lround(s));
  char buf[32];
  if (t >= 3600)
    std::snprintf(buf, sizeof buf, "%ldh%02ldm", t / 3600, (t / 60) % 60);
  else if (t >= 60)
    std::snprintf(buf, sizeof buf, "%ldm%02lds", t / 60, t % 60);
  else
    std::snprintf(buf, sizeof buf, "%lds", t);
  return buf;
}

Progress::Progress(std::string label, std::string unit, ProgressOptions opt)
    : label_(std::move(label)), unit_(std::move(unit)), opt_(std::move(opt)) {
  if (opt_.mode == ProgressMode::kAuto)
    opt_.mode =
        (opt_.out && isatty(fileno(opt_.out))) ? ProgressMode::kTerminal : ProgressMode::kPlain;
  if (!opt_.out) opt_.mode = ProgressMode::kQuiet;
  if (opt_.check_every < 1) opt_.check_every = 1;
}

double Progress::now() const {
  if (opt_.clock) return opt_.clock();
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}

void Progress::tick(int64_t step, double value, size_t cracks, double fraction_done) {
  if (opt_.mode == ProgressMode::kQuiet) return;
  double t = now();
  if (!started_) {
    // The first tick sets the origin; a resumed run starts its ETA from here.
    started_ = true;
    t_start_ = t_last_ = t;
    f_start_ = fraction_done;
    step_last_ = step;
    return;
  }
  double period = opt_.mode == ProgressMode::kTerminal ? opt_.terminal_period : opt_.plain_period;
  if (t - t_last_ < period) return;
  print(step, value, cracks, fraction_done, t, false);
}

void Progress::print(int64_t step, double value, size_t cracks, double f, double t, bool final) {
  double dt = t - t_last_;
  double rate = dt > 0 ? static_cast<double>(step - step_last_) / dt : 0.0;
  double df = f - f_start_;
  double eta = df > 0 ? (t - t_start_) * (1.0 - f) / df : -1.0;
  char buf[256];
  int n = std::snprintf(buf, sizeof buf, "step %lld  %s %.4g%s%s", static_cast<long long>(step),
                        label_.c_str(), value, unit_.empty() ? "" : " ", unit_.c_str());
  std::string line = opt_.prefix + std::string(buf, n > 0 ? static_cast<size_t>(n) : 0);
  if (!opt_.counter.empty()) line += "  " + opt_.counter + " " + std::to_string(cracks);
  n = std::snprintf(buf, sizeof buf, "  %.0f steps/s", rate);
  line += std::string(buf, n > 0 ? static_cast<size_t>(n) : 0);
  if (final)
    line += "  done in " + format_duration(t - t_start_);
  else
    line += "  " + std::to_string(static_cast<int>(std::lround(100 * f))) + "%  ETA " +
            format_duration(eta);
  if (opt_.mode == ProgressMode::kTerminal)
    std::fprintf(opt_.out, "\r%s\33[K%s", line.c_str(), final ? "\n" : "");
  else
    std::fprintf(opt_.out, "%s\n", line.c_str());
  std::fflush(opt_.out);
  ++lines_;
  t_last_ = t;
  step_last_ = step;
  width_ = line.size();
}

void Progress::finish(int64_t step, double value, size_t cracks) {
  if (opt_.mode == ProgressMode::kQuiet) return;
  double t = now();
  if (!started_) {
    t_start_ = t_last_ = t;
    step_last_ = step;
    started_ = true;
  }
  print(step, value, cracks, 1.0, t, true);
}

}  // namespace rockcut
