// rockcut: builds a FrameData from core's state (reads core headers only).
#pragma once
#include <cstddef>  // engine/state.hpp uses size_t without including it
#include <vector>

#include "engine/state.hpp"
#include "engine/walls.hpp"
#include "render/frame_view.hpp"

namespace rockcut::render {

// Discs (x, y, r; displacement from x0, y0 when set; speed), cracks (a segment
// centred at the contact point, full length CrackEvent::length) and walls with
// their group names. fragment and broken_bonds are left empty; set
// fragment from the fragment analysis, or use the overload with bonds.
FrameData snapshot(const ParticleState& p, const std::vector<CrackEvent>& cracks,
                   const WallSet& walls);
// Also counts the broken bonds of every disc.
FrameData snapshot(const ParticleState& p, const BondState& bonds,
                   const std::vector<CrackEvent>& cracks, const WallSet& walls);

}  // namespace rockcut::render
