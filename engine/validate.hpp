// rockcut: the engine's invariants, checked after every rebuild in the builds with
// ROCKCUT_VALIDATE (the debug and asan presets): the two pair lists, the bonds and the
// gather's plan agree with each other. A violation is a bug of the engine, not of the
// input: it throws std::logic_error naming the invariant and the pair.
#pragma once
#include "engine/model.hpp"
#include "engine/scratch.hpp"

namespace rockcut {

// The pair lists and the bonds alone; rebuilt: right after a rebuild (no dead bonds left
// in the bond list).
void validate_pairs(const Model& m, bool rebuilt);
// ... and the gather plan of s.
void validate_lists(const Model& m, const Scratch& s, bool rebuilt);

}  // namespace rockcut
