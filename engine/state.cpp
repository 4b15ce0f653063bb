// rockcut: bookkeeping methods of the state containers.
#include "engine/state.hpp"

#include <algorithm>
#include <cmath>

#include "engine/fields.hpp"

namespace rockcut {

void ParticleState::resize(size_t n) { fields::resize(*this, n); }

size_t ParticleState::add(double px, double py, double radius, double density, double thickness,
                          uint16_t material) {
  const size_t k = size();
  resize(k + 1);
  x[k] = x0[k] = px;
  y[k] = y0[k] = py;
  r[k] = radius;
  const double mass = density * M_PI * radius * radius * thickness;
  m[k] = mass;
  inertia[k] = 0.5 * mass * radius * radius;
  inv_m[k] = 1.0 / mass;
  inv_i[k] = 1.0 / inertia[k];
  mat[k] = material;
  fix[k] = kFree;
  id[k] = static_cast<uint32_t>(k);
  return k;
}

void ParticleState::compact(const std::vector<char>& keep) { fields::compact(*this, keep); }

size_t BondState::intact_count() const {
  return static_cast<size_t>(std::count(intact.begin(), intact.end(), 1));
}

void BondState::add(uint32_t a, uint32_t b, double tn_, double ts_) {
  i.push_back(a);
  j.push_back(b);
  tn.push_back(tn_);
  ts.push_back(ts_);
  intact.push_back(1);
  break_step.push_back(-1);
}

}  // namespace rockcut
