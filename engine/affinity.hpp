// rockcut: binding the threads of a parallel batch to CPUs (engine_step.cpp).
//
// Unbound, the two threads of a step drift between the cores of this project's 2-core VM
// and take their caches' misses with them: the default cut's loop on 2 threads took a
// median 23.3 s unbound against 12.7 s bound (OMP_PROC_BIND=true, or this binding), 1 thread
// 22.9 s (docs/findings/speed.md, "Thread binding"). OMP_PROC_BIND must be set before the program
// starts, so the engine binds its own team instead, unless the user asked for a binding
// (OMP_PROC_BIND, OMP_PLACES or GOMP_CPU_AFFINITY set: theirs is kept) or ROCKCUT_BIND=0.
#pragma once

namespace rockcut {

// The team's CPUs, chosen on the first call of the process from the calling (master)
// thread's CPU and its allowed set: thread t takes the t-th allowed CPU from the master's
// (as OpenMP's "close"). Only a team that fills the allowed set binds (2 threads on 2 cores,
// or a scheduler's cpuset): a smaller one could be bound onto another job's cores, where
// unbound the kernel would spread them. None where the user set a binding or ROCKCUT_BIND=0.
class TeamBinding {
 public:
  // Serial, before the region: decides whether this batch binds.
  explicit TeamBinding(int nt);
  // In the region, by each thread: the workers bind once for the process (their pool
  // threads live on); the master only for the batch, since it spawns threads and
  // processes afterwards (movie encoder, sweep runs) that would inherit one CPU.
  void enter(int t) const;
  // Serial, after the region: the master's own CPU set is given back.
  ~TeamBinding();
  TeamBinding(const TeamBinding&) = delete;
  TeamBinding& operator=(const TeamBinding&) = delete;

 private:
  bool on_ = false;
};

}  // namespace rockcut
