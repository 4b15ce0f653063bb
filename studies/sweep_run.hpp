// rockcut: running a sweep's rows as child processes, a few at a time.
#pragma once
#include <vector>

#include "studies/sweep.hpp"

namespace rockcut {

// Runs the rows (all, or those listed in `only`, in that order), at most o.jobs at a
// time. A failed row writes DIR/row/error.log (command, exit code, last stderr lines)
// and does not stop the others. SIGINT/SIGTERM: the running children get one SIGTERM
// (cuts checkpoint and stop), no new row starts, and the result says stopped.
SweepResult run_sweep(const SweepTable& t, const SweepOptions& o,
                      const std::vector<size_t>* only = nullptr);

}  // namespace rockcut
