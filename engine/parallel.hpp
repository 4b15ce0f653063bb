// rockcut: when the per-disc and per-contact loops open a parallel region.
#pragma once

namespace rockcut {

// Below this many discs a step runs on one thread: the barriers of a parallel step (three
// a step, engine_step.cpp) cost more than half of a small step on 2 cores. The default cut
// (4,982 discs) runs parallel (docs/dev/performance.md, "Threads"). A compile-time constant;
// -DROCKCUT_PARALLEL_MIN_DISCS=N overrides it for measurements.
#ifdef ROCKCUT_PARALLEL_MIN_DISCS
constexpr long kParallelMinDiscs = ROCKCUT_PARALLEL_MIN_DISCS;
#else
constexpr long kParallelMinDiscs = 2048;
#endif

}  // namespace rockcut
