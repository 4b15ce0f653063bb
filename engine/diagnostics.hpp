// rockcut: stability guard, energies and the state hash: read-only views of a Model.
#pragma once
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "engine/model.hpp"

namespace rockcut {

// Thrown when the run becomes unstable; what() holds the diagnosis.
struct Unstable : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Throws Unstable with a diagnosis (the disc, its position, overlap, velocity and a
// stable timestep) if the state is not finite or has run away.
void check_stability(const Model& m);

// Disc indices in ascending id: the order of every sum over discs that a result shows.
std::vector<size_t> id_order(const ParticleState& p);

// Pair indices in ascending (id of i, id of j): the order of every sum over pairs that a
// result shows.
std::vector<size_t> pair_order(const Model& m);

// Kinetic energy of the discs (translation and rotation) [J], from the half-step velocities.
double kinetic_energy(const ParticleState& p);
// Strain energy stored in the contact and wall springs and the parallel bonds [J].
double strain_energy(const Model& m);
// One disc pair that carries force, named by the discs' ids (lo < hi).
struct PairForce {
  uint32_t lo, hi;  // ParticleState::id of the two discs
  double fn, fs;    // contact normal and shear force [N]
  bool bonded;      // an intact bond holds the pair
};
// Every pair of the model with a nonzero force or an intact bond, sorted by (lo, hi):
// the same list whatever the engine's internal disc and pair order.
std::vector<PairForce> pair_forces(const Model& m);

// Hash of the physical state in the discs' id order (positions, velocities, spins, the
// pair forces of pair_forces, parallel-bond forces, the crack log): equal hashes mean
// bit-identical states, whatever the internal order of discs and pairs.
uint64_t state_hash(const Model& m);

}  // namespace rockcut
