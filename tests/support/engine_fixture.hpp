// rockcut tests: small hand-built models.
#pragma once
#include <cmath>

#include "engine/engine.hpp"

namespace rockcut::test {

// A model with one material and no damping.
inline Model make_model(double kn = 1e8, double ks = 1e8, double mu = 0.5) {
  Model m;
  Material mat;
  mat.kn = kn;
  mat.ks = ks;
  mat.mu = mu;
  m.params.materials = {mat};
  m.params.sim.damping = DampingKind::kNone;
  return m;
}

// Installs a contact bond on the pair (i, j) of the engine's contact list.
inline void bond_pair(Model& m, uint32_t i, uint32_t j, double tn, double ts,
                      BondModel model = BondModel::kContact) {
  m.bonds.model = model;
  for (size_t k = 0; k < m.contacts.size(); ++k)
    if (m.contacts.i[k] == i && m.contacts.j[k] == j) m.contacts.bond[k] = int32_t(m.bonds.size());
  m.bonds.add(i, j, tn, ts);
}

}  // namespace rockcut::test
