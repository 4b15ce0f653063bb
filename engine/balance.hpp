// rockcut: how a parallel stage's items are split between the threads of a batch.
//
// Any split of the pairs or of the discs gives the same bits: each item's outputs are its
// own, and the only reductions over a stage are a count of breaks and a largest
// displacement. So the split may follow measured times. On the shared 2-core VM the two
// threads ran a stage 7-36 % apart over a run, either one the slower
// (docs/findings/speed.md, 2026-12-22): an even split leaves the faster one waiting at
// every barrier. The split moves in whole blocks of four (the kernels' lanes), from the
// range's start, so every block is the one a single thread would evaluate.
#pragma once
#include <cstddef>

namespace rockcut {

// False where ROCKCUT_BALANCE=0 asks for even shares (to measure what the balance buys).
bool share_balance_wanted();

class ShareBalance {
 public:
  static constexpr int kMaxThreads = 64;

  // Thread t's share [begin, end) of n items among nt threads: contiguous, in thread
  // order, covering [0, n), each boundary a multiple of 4.
  void share(size_t n, int t, int nt, size_t& begin, size_t& end) const;
  // After a stage: thread t did items[t] items in seconds[t]. Moves each thread's weight a
  // step towards its measured rate; a thread count other than the last resets them.
  void update(int nt, const size_t* items, const double* seconds);
  // Sets the weights of nt threads (each clamped to [0.2, 5]): the shares are then
  // proportional to them, until the next update.
  void set(int nt, const double* weights);
  // The fraction of the items thread t is given now (for tests and reports).
  double fraction(int t, int nt) const;

 private:
  size_t cut(size_t blocks, int k, int nt) const;
  int nt_ = 0;  // the thread count the weights are for; 0: even shares
  double weight_[kMaxThreads] = {};
};

}  // namespace rockcut
