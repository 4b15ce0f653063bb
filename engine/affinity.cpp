// rockcut: binding the threads of a parallel batch to CPUs (see affinity.hpp).
#include "engine/affinity.hpp"

#include <sched.h>

#include <cstdlib>
#include <cstring>
#include <mutex>
#include <vector>

namespace rockcut {
namespace {

struct Plan {
  bool wanted = false;
  cpu_set_t master_mask{};  // the master's allowed set when the plan was made
  std::vector<int> cpus;    // the allowed CPUs, from the master's onwards
};

bool user_binds() {
  for (const char* v : {"OMP_PROC_BIND", "OMP_PLACES", "GOMP_CPU_AFFINITY"})
    if (std::getenv(v) != nullptr) return true;
  const char* b = std::getenv("ROCKCUT_BIND");
  return b != nullptr && std::strcmp(b, "0") == 0;
}

const Plan& plan() {
  static Plan p;
  static std::once_flag once;
  std::call_once(once, [] {
    if (user_binds() || sched_getaffinity(0, sizeof p.master_mask, &p.master_mask) != 0) return;
    std::vector<int> allowed;
    for (int c = 0; c < CPU_SETSIZE; ++c)
      if (CPU_ISSET(c, &p.master_mask)) allowed.push_back(c);
    const int here = sched_getcpu();
    size_t first = 0;
    for (size_t k = 0; k < allowed.size(); ++k)
      if (allowed[k] == here) first = k;
    for (size_t k = 0; k < allowed.size(); ++k)
      p.cpus.push_back(allowed[(first + k) % allowed.size()]);
    p.wanted = true;
  });
  return p;
}

void bind_to(int cpu) {
  cpu_set_t one;
  CPU_ZERO(&one);
  CPU_SET(cpu, &one);
  (void)sched_setaffinity(0, sizeof one, &one);  // a refusal leaves the thread unbound
}

}  // namespace

TeamBinding::TeamBinding(int nt) {
  const Plan& p = plan();
  on_ = nt > 1 && p.wanted && size_t(nt) == p.cpus.size();
}

void TeamBinding::enter(int t) const {
  if (!on_) return;
  const Plan& p = plan();
  if (t == 0) {
    bind_to(p.cpus[0]);
    return;
  }
  thread_local int bound = -1;
  if (bound != p.cpus[size_t(t)]) {
    bind_to(p.cpus[size_t(t)]);
    bound = p.cpus[size_t(t)];
  }
}

TeamBinding::~TeamBinding() {
  if (on_) (void)sched_setaffinity(0, sizeof(cpu_set_t), &plan().master_mask);
}

}  // namespace rockcut
