// rockcut: a progress line on stderr, cheap enough to call every step.
#pragma once
#include <cstdint>
#include <cstdio>
#include <functional>
#include <string>

namespace rockcut {

enum class ProgressMode { kAuto, kTerminal, kPlain, kQuiet };

struct ProgressOptions {
  ProgressMode mode = ProgressMode::kAuto;  // kAuto: kTerminal if isatty(out), else kPlain
  std::FILE* out = stderr;
  int check_every = 64;            // calls between clock reads
  double terminal_period = 0.25;   // seconds between redraws of the live line
  double plain_period = 10.0;      // seconds between plain lines
  std::function<double()> clock;   // seconds; empty: steady_clock (tests inject their own)
  std::string prefix;              // printed before "step" (e.g. "specimen generation: ")
  std::string counter = "cracks";  // name of the count shown; empty: no count
};

// On a terminal one line is redrawn in place ("\r...\33[K"); elsewhere a line is printed
// every plain_period; kQuiet prints nothing. The caller names the progress variable
// (e.g. "penetration", "mm") and gives the fraction of the run done for the ETA.
class Progress {
 public:
  Progress(std::string label, std::string unit, ProgressOptions opt = {});
  // Called every step; reads the clock only every check_every calls.
  void update(int64_t step, double value, size_t cracks, double fraction_done) {
    if (++calls_ < opt_.check_every) return;
    calls_ = 0;
    tick(step, value, cracks, fraction_done);
  }
  // Prints the final state and ends the live line.
  void finish(int64_t step, double value, size_t cracks);
  ProgressMode mode() const { return opt_.mode; }
  int lines_printed() const { return lines_; }

 private:
  void tick(int64_t step, double value, size_t cracks, double fraction_done);
  void print(int64_t step, double value, size_t cracks, double fraction_done, double now,
             bool final);
  double now() const;

  std::string label_, unit_;
  ProgressOptions opt_;
  int calls_ = 0;
  int lines_ = 0;
  bool started_ = false;
  double t_start_ = 0, t_last_ = 0, f_start_ = 0;
  int64_t step_last_ = 0;
  size_t width_ = 0;
};

// "1h02m", "3m05s", "12s"; "?" for a negative or non-finite time.
std::string format_duration(double seconds);

}  // namespace rockcut
