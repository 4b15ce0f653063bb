// rockcut: the chip outlined by the crack network, detached or not.
//
// The detached chip (docs/dev/model.md, "Fragments") is a cluster of discs joined by intact bonds
// with no path to the fixed boundary. At 2 mm penetration the main tensile crack of a cut runs from
// the crushing zone to the free surface, but a few bonds along it may still hold, so no chip is
// detached yet. The paper read its chip off the crack map; this reads it off the crack network:
// every intact bond whose contact point lies within half the chain link distance of a crack counts
// as cut, which closes exactly the gaps a crack chain may have (consecutive cracks of a chain are
// closer than the link distance), and the fragments are found again. The largest is the outlined
// chip.
#pragma once
#include <cstdint>
#include <vector>

#include "analysis/fragments.hpp"
#include "engine/state.hpp"

namespace rockcut {

// Bonds as find_fragments should see them: intact only if intact in `bonds` and no
// crack point (from the discs' final positions) lies within seal_radius [m] of the
// bond's contact point. Cracks after max_penetration are ignored.
BondState sealed_bonds(const ParticleState& p, const BondState& bonds,
                       const std::vector<CrackEvent>& cracks, double seal_radius,
                       double max_penetration);

// The fragments of the sealed network (find_fragments on sealed_bonds).
FragmentResult outlined_fragments(const ParticleState& p, const BondState& bonds,
                                  const std::vector<CrackEvent>& cracks,
                                  const std::vector<uint8_t>& boundary,
                                  const std::vector<uint32_t>& initial_bonds, double seal_radius,
                                  double max_penetration);

}  // namespace rockcut
