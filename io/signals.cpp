// rockcut: SIGINT/SIGTERM set a flag so the driver can finish the step, checkpoint and exit.
#include "io/signals.hpp"

#include <signal.h>

#include <atomic>
#include <csignal>

namespace rockcut {

namespace {

// sig_atomic_t-sized lock-free atomic: safe to store from a handler.
std::atomic<int> g_stop{0};
static_assert(std::atomic<int>::is_always_lock_free);

extern "C" void on_stop_signal(int signum) {
  if (g_stop.load(std::memory_order_relaxed) != 0) {
    std::signal(signum, SIG_DFL);
    std::raise(signum);
    return;
  }
  g_stop.store(signum, std::memory_order_relaxed);
}

}  // namespace

void install_stop_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;  // slow writes in progress continue rather than fail with EINTR
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

bool stop_requested() { return g_stop.load(std::memory_order_relaxed) != 0; }
int stop_signal() { return g_stop.load(std::memory_order_relaxed); }
void clear_stop_request() { g_stop.store(0, std::memory_order_relaxed); }
void request_stop(int signum) { g_stop.store(signum, std::memory_order_relaxed); }

}  // namespace rockcut
