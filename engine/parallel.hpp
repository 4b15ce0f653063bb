// rockcut: when the per-disc and per-contact loops open a parallel region.
#pragma once

namespace rockcut {

// Below this many discs a parallel region costs more than it saves on 2 cores: the default
// cut (4,982 discs) ran its loop in 21.4 s on 1 thread and 29.3 s on 2 with regions opened
// from 1,024 discs (docs/performance.md, "Threads and scene size"). A compile-time constant so that
// the loops stay plain; -DROCKCUT_PARALLEL_MIN_DISCS=N overrides it for measurements.
#ifdef ROCKCUT_PARALLEL_MIN_DISCS
constexpr long kParallelMinDiscs = ROCKCUT_PARALLEL_MIN_DISCS;
#else
constexpr long kParallelMinDiscs = 2048;
#endif
// A bonded packing has about two contacts a disc.
constexpr long kParallelMinContacts = 2 * kParallelMinDiscs;

}  // namespace rockcut
