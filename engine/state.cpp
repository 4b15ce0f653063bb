// rockcut: bookkeeping methods of the state containers.
#include "engine/state.hpp"

#include <algorithm>
#include <cmath>

namespace rockcut {

void ParticleState::resize(size_t n) {
  for (auto* v :
       {&x, &y, &vx, &vy, &w, &theta, &fx, &fy, &t, &r, &inv_m, &inv_i, &m, &inertia, &x0, &y0})
    v->resize(n, 0.0);
  mat.resize(n, 0);
  fix.resize(n, kFree);
  id.resize(n, 0);
}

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
  id[k] = static_cast<uint32_t>(k);
  return k;
}

void ParticleState::compact(const std::vector<char>& keep) {
  size_t out = 0;
  for (size_t k = 0; k < size(); ++k) {
    if (!keep[k]) continue;
    for (auto* v :
         {&x, &y, &vx, &vy, &w, &theta, &fx, &fy, &t, &r, &inv_m, &inv_i, &m, &inertia, &x0, &y0})
      (*v)[out] = (*v)[k];
    mat[out] = mat[k];
    fix[out] = fix[k];
    id[out] = id[k];
    ++out;
  }
  resize(out);
}

size_t BondState::intact_count() const {
  return static_cast<size_t>(std::count(intact.begin(), intact.end(), 1));
}

}  // namespace rockcut
