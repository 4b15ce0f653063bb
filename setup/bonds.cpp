// rockcut: bond installation with seeded truncated-normal strengths.
#include "setup/bonds.hpp"

#include <cmath>
#include <random>
#include <stdexcept>

#include "engine/neighbor.hpp"
#include "engine/scratch.hpp"
#include "setup/specimen.hpp"

namespace rockcut {

double truncated_normal(double mean, double std, uint64_t (*next)(void*), void* state) {
  if (std <= 0.0) return mean;
  if (mean <= 0.0) throw std::runtime_error("bonds: strength mean must be positive");
  for (;;) {
    // Box-Muller; 1 - u keeps the logarithm finite.
    const double u1 = 1.0 - uniform01(next(state)), u2 = uniform01(next(state));
    const double z = std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
    const double v = mean + std * z;
    if (v > 0.0) return v;
  }
}

namespace {
uint64_t next_mt(void* s) { return (*static_cast<std::mt19937_64*>(s))(); }
}  // namespace

size_t install_bonds(Model& m, const Material& mat, double gap_tol, uint64_t seed) {
  if (mat.bond == BondModel::kNone) return 0;
  if (m.bonds.size() > 0 && m.bonds.model != mat.bond)
    throw std::runtime_error("bonds: one bond model per model (have another already)");
  const bool contact = mat.bond == BondModel::kContact;
  const double tn_mean = contact ? mat.tn_mean : mat.pb_tn_mean;
  const double tn_std = contact ? mat.tn_std : mat.pb_tn_std;
  const double ts_mean = contact ? mat.ts_mean : mat.pb_ts_mean;
  const double ts_std = contact ? mat.ts_std : mat.pb_ts_std;
  if (!(tn_mean > 0.0 && ts_mean > 0.0))
    throw std::runtime_error("bonds: material '" + mat.name + "' has no positive bond strengths");
  // A pair list with the generation's skin, so that near contacts are candidates.
  Scratch s;
  if (m.skin <= 0.0) {
    double rmax = 0.0;
    for (double r : m.p.r) rmax = std::max(rmax, r);
    m.skin = m.params.sim.skin_fraction * rmax;
  }
  rebuild_neighbours(m, s);
  int mat_index = -1;
  for (size_t q = 0; q < m.params.materials.size(); ++q)
    if (m.params.materials[q].name == mat.name) mat_index = int(q);
  std::mt19937_64 rng(seed);
  BondState& b = m.bonds;
  b.model = mat.bond;
  ContactList& c = m.contacts;
  const ParticleState& p = m.p;
  size_t added = 0;
  for (size_t k = 0; k < c.size(); ++k) {
    const uint32_t i = c.i[k], j = c.j[k];
    if (c.bond[k] >= 0) continue;
    if (mat_index >= 0 && (p.mat[i] != mat_index || p.mat[j] != mat_index)) continue;
    const double gap = std::hypot(p.x[j] - p.x[i], p.y[j] - p.y[i]) - p.r[i] - p.r[j];
    if (gap >= gap_tol) continue;
    c.bond[k] = int32_t(b.size());
    const double tn = truncated_normal(tn_mean, tn_std, next_mt, &rng);
    b.add(i, j, tn, truncated_normal(ts_mean, ts_std, next_mt, &rng));
    ++added;
  }
  // Walls added after this, or a new Engine, must see a fresh list.
  m.need_rebuild = true;
  return added;
}

}  // namespace rockcut
