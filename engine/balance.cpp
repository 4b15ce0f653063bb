// rockcut: the thread shares of a parallel stage, moved towards the measured speeds
// (balance.hpp).
#include "engine/balance.hpp"

#include <algorithm>
#include <cstdlib>
#include <cstring>

namespace rockcut {
namespace {

// A weight moves this far towards a new measurement a stage: some 20 stages (a few
// milliseconds of the default cut) to follow a change of speed, and a stage's jitter
// (an interrupt, a page fault) moves a share by a few per cent of its error only.
constexpr double kStep = 0.05;
// No thread is given less than a fifth or more than five times the even share.
constexpr double kLow = 0.2, kHigh = 5.0;

}  // namespace

bool share_balance_wanted() {
  static const bool wanted = [] {
    const char* v = std::getenv("ROCKCUT_BALANCE");
    return v == nullptr || std::strcmp(v, "0") != 0;
  }();
  return wanted;
}

// Boundary k of nt: the first block of thread k. Every thread computes each boundary with
// the same operations in the same order, so thread t's end is thread t + 1's begin.
size_t ShareBalance::cut(size_t blocks, int k, int nt) const {
  if (k <= 0) return 0;
  if (k >= nt) return blocks;
  if (nt_ != nt) return blocks * size_t(k) / size_t(nt);
  double below = 0.0, total = 0.0;
  for (int u = 0; u < nt; ++u) (u < k ? below : total) += weight_[u];
  total += below;
  return std::min(blocks, size_t(double(blocks) * (below / total)));
}

void ShareBalance::share(size_t n, int t, int nt, size_t& begin, size_t& end) const {
  const size_t blocks = (n + 3) / 4;
  begin = std::min(n, 4 * cut(blocks, t, nt));
  end = std::min(n, 4 * cut(blocks, t + 1, nt));
}

void ShareBalance::update(int nt, const size_t* items, const double* seconds) {
  if (nt < 2 || nt > kMaxThreads) return;
  if (nt_ != nt) {
    std::fill(weight_, weight_ + nt, 1.0);
    nt_ = nt;
  }
  // Rates relative to their mean; a thread with no items or no measurable time says
  // nothing this stage.
  double rate[kMaxThreads], sum = 0.0;
  for (int t = 0; t < nt; ++t) {
    if (items[t] == 0 || !(seconds[t] > 0.0)) return;
    rate[t] = double(items[t]) / seconds[t];
    sum += rate[t];
  }
  for (int t = 0; t < nt; ++t) {
    const double target = rate[t] * nt / sum;
    weight_[t] = std::clamp(weight_[t] + kStep * (target - weight_[t]), kLow, kHigh);
  }
}

void ShareBalance::set(int nt, const double* weights) {
  if (nt < 1 || nt > kMaxThreads) return;
  for (int t = 0; t < nt; ++t) weight_[t] = std::clamp(weights[t], kLow, kHigh);
  nt_ = nt;
}

double ShareBalance::fraction(int t, int nt) const {
  if (nt_ != nt) return 1.0 / nt;
  double total = 0.0;
  for (int u = 0; u < nt; ++u) total += weight_[u];
  return weight_[t] / total;
}

}  // namespace rockcut
