// rockcut: stability guard, energies and the state hash: read-only views of a Model.
#pragma once
#include <cstdint>
#include <stdexcept>

#include "engine/model.hpp"

namespace rockcut {

// Thrown when the run becomes unstable; what() holds the diagnosis.
struct Unstable : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Throws Unstable with a diagnosis (the disc, its position, overlap, velocity and a
// stable timestep) if the state is not finite or has run away.
void check_stability(const Model& m);

// Kinetic energy of the discs (translation and rotation) [J], from the half-step velocities.
double kinetic_energy(const ParticleState& p);
// Strain energy stored in the contact and wall springs and the parallel bonds [J].
double strain_energy(const Model& m);
// Order-fixed hash of positions, velocities and contact forces: equal hashes mean
// bit-identical states.
uint64_t state_hash(const Model& m);

}  // namespace rockcut
