// rockcut: stored energies and the energy balance (see energy.hpp).
#include "engine/energy.hpp"

#include "engine/diagnostics.hpp"
#include "engine/forces.hpp"
#include "kernels/contact_laws.hpp"

namespace rockcut {

StoredEnergy stored_energy(const Model& m) {
  const ParticleState& p = m.p;
  const ContactList& c = m.contacts;
  const MaterialTable mt = material_table(m.params);
  StoredEnergy e;
  for (size_t q : id_order(p)) {
    e.kinetic_translation += 0.5 * p.m[q] * (p.vx[q] * p.vx[q] + p.vy[q] * p.vy[q]);
    e.kinetic_rotation += 0.5 * p.inertia[q] * p.w[q] * p.w[q];
  }
  for (size_t k : pair_order(m)) {
    if (!c.active(k)) continue;
    const size_t pm = mt.pair(p.mat[c.i[k]], p.mat[c.j[k]]);
    e.strain_contacts += kernels::spring_energy(mt.kn_pair[pm], mt.ks_pair[pm], c.fn[k], c.fs[k]);
    if (m.bonds.model == BondModel::kParallel && holds_bond(c, m.bonds, k))
      e.strain_bonds += kernels::parallel_bond_energy(parallel_bond_consts(m, mt, c.i[k], c.j[k]),
                                                      c.pb_fn[k], c.pb_fs[k], c.pb_m[k]);
  }
  const WallContactList& wc = m.wall_contacts;
  for (size_t q = 0; q < wc.size(); ++q) {
    if (wc.fn[q] <= 0.0) continue;
    const Wall& w = m.walls.walls[wc.w[q]];
    const uint16_t mi = p.mat[wc.p[q]];
    e.strain_walls += kernels::spring_energy(kernels::series(mt.kn[mi], w.kn),
                                             kernels::series(mt.ks[mi], w.ks), wc.fn[q], wc.fs[q]);
  }
  return e;
}

double energy_balance_error(const EnergyLedger& e, const StoredEnergy& start,
                            const StoredEnergy& now) {
  return (e.boundary_work + e.body_work) - (now.total() - start.total()) -
         (e.friction + e.local_damping + e.viscous + e.bond_break);
}

}  // namespace rockcut
