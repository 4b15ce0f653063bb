// rockcut: bond installation at every contact and near-contact of a specimen.
#pragma once
#include <cstdint>

#include "engine/model.hpp"

namespace rockcut {

// Installs a bond of the material's model (contact or parallel) between every pair
// of discs of material mat whose gap is below gap_tol [m], with strengths drawn from
// normal distributions truncated to positive values (redrawn while <= 0) with a
// std::mt19937_64 seeded by seed, in contact order: same model and seed, same bonds.
// Rebuilds m.contacts; make a new Engine afterwards. Returns the number installed.
size_t install_bonds(Model& m, const Material& mat, double gap_tol, uint64_t seed);

// One draw of N(mean, std) truncated to (0, inf) (portable Box-Muller, not
// std::normal_distribution, so the numbers do not depend on the standard library).
double truncated_normal(double mean, double std, uint64_t (*next)(void*), void* state);

}  // namespace rockcut
