// The threads' shares of a parallel stage (engine/balance.hpp): what they cover, and where
// the measured times move them.
#include <gtest/gtest.h>

#include <vector>

#include "engine/balance.hpp"

using namespace rockcut;

namespace {

// Checks that the nt shares of n items are contiguous, in thread order, cover [0, n) and
// start on blocks of four; returns each one's size.
std::vector<size_t> shares(const ShareBalance& b, size_t n, int nt) {
  std::vector<size_t> size;
  size_t next = 0;
  for (int t = 0; t < nt; ++t) {
    size_t begin, end;
    b.share(n, t, nt, begin, end);
    EXPECT_EQ(begin, next) << "thread " << t << " of " << nt << ", " << n << " items";
    EXPECT_LE(begin, end);
    EXPECT_EQ(begin % 4, 0u);
    size.push_back(end - begin);
    next = end;
  }
  EXPECT_EQ(next, n);
  return size;
}

// Steps of a stage where thread t does an item in cost[t] seconds.
void run(ShareBalance& b, size_t n, const std::vector<double>& cost, int stages) {
  const int nt = int(cost.size());
  for (int s = 0; s < stages; ++s) {
    const std::vector<size_t> items = shares(b, n, nt);
    std::vector<double> seconds(nt);
    for (int t = 0; t < nt; ++t) seconds[t] = double(items[t]) * cost[t];
    b.update(nt, items.data(), seconds.data());
  }
}

}  // namespace

// Before any measurement the shares are the even blocks the engine always used.
TEST(ShareBalance, EvenSharesBeforeAnyMeasurement) {
  const ShareBalance b;
  for (size_t n : {0, 1, 3, 4, 5, 17, 4995, 20000})
    for (int nt : {1, 2, 3, 4}) {
      const std::vector<size_t> got = shares(b, n, nt);
      const size_t blocks = (n + 3) / 4;
      for (int t = 0; t < nt; ++t) {
        const size_t begin = std::min(n, 4 * (blocks * size_t(t) / size_t(nt)));
        const size_t end = std::min(n, 4 * (blocks * size_t(t + 1) / size_t(nt)));
        EXPECT_EQ(got[t], end - begin) << n << " items, thread " << t << " of " << nt;
      }
    }
}

// A thread half as fast as the other ends with a third of the items: the split where both
// take the same time.
TEST(ShareBalance, SharesMoveToEqualTimes) {
  ShareBalance b;
  run(b, 20000, {1e-8, 2e-8}, 400);
  EXPECT_NEAR(b.fraction(0, 2), 2.0 / 3.0, 0.005);
  const std::vector<size_t> items = shares(b, 20000, 2);
  EXPECT_NEAR(double(items[0]) * 1e-8, double(items[1]) * 2e-8, 0.01 * double(items[0]) * 1e-8);
  // And back when the speeds swap.
  run(b, 20000, {3e-8, 1e-8}, 400);
  EXPECT_NEAR(b.fraction(0, 2), 0.25, 0.005);
  // Three threads, the middle one slow.
  ShareBalance c;
  run(c, 30000, {1e-8, 4e-8, 1e-8}, 400);
  EXPECT_NEAR(c.fraction(1, 3), 1.0 / 9.0, 0.005);
}

// A thread that stalls keeps a share (its weight stops at a fifth of the even one), so a
// long interruption cannot leave it nothing; a stage with no items or no time moves nothing.
TEST(ShareBalance, StalledThreadKeepsAShareAndEmptyMeasurementsAreIgnored) {
  ShareBalance b;
  run(b, 20000, {1e-8, 1e-5}, 400);
  const std::vector<size_t> items = shares(b, 20000, 2);
  EXPECT_GT(items[1], 0u);
  EXPECT_NEAR(b.fraction(1, 2), 0.2 / (0.2 + 2.0), 0.002);  // the other weight: 2
  const double before = b.fraction(0, 2);
  const size_t none[2] = {0, 100};
  const double secs[2] = {1e-3, 1e-3};
  b.update(2, none, secs);
  const size_t some[2] = {100, 100};
  const double zero[2] = {0.0, 1e-3};
  b.update(2, some, zero);
  EXPECT_EQ(b.fraction(0, 2), before);
}

// Weights measured for two threads say nothing of three: a new count starts even.
TEST(ShareBalance, AnotherThreadCountStartsEven) {
  ShareBalance b;
  run(b, 20000, {1e-8, 3e-8}, 100);
  EXPECT_GT(b.fraction(0, 2), 0.6);
  EXPECT_DOUBLE_EQ(b.fraction(0, 3), 1.0 / 3.0);
  run(b, 20000, {1e-8, 1e-8, 1e-8}, 1);
  EXPECT_NEAR(b.fraction(0, 3), 1.0 / 3.0, 1e-3);
  const double w[2] = {1.0, 100.0};  // clamped to 5
  b.set(2, w);
  EXPECT_NEAR(b.fraction(1, 2), 5.0 / 6.0, 1e-12);
}
