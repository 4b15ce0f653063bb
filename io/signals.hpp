// rockcut: SIGINT/SIGTERM set a flag so the driver can finish the step, checkpoint and exit.
#pragma once

namespace rockcut {

// Installs the handlers (idempotent). A second signal while one is pending restores
// the default action and re-raises, so a stuck run can still be killed with a second ^C.
void install_stop_handlers();
// True once SIGINT or SIGTERM arrived (async-signal-safe flag).
bool stop_requested();
// The signal number that asked to stop, 0 if none.
int stop_signal();
// Clears the flag (tests; a driver that resumes after handling a stop).
void clear_stop_request();
// Sets the flag as a signal would (tests, or a driver's own stop condition).
void request_stop(int signum);

}  // namespace rockcut
