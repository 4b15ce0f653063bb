// rockcut: the energy budget of a run, in PFC's terms (energy tracing).
//
// While SimParams::energy is on, the step adds each term's work of the step to the
// Model's EnergyLedger; the stored energies are computed from the state when asked.
// The balance, input - change of stored - dissipated - released, is the integration's
// error: the centred-difference scheme conserves energy only as the step shrinks.
#pragma once

namespace rockcut {

struct Model;

// Accumulated since the run started [J].
struct EnergyLedger {
  double boundary_work = 0;  // work of the walls on the discs (sum of F . v_wall dt)
  double body_work = 0;      // work of gravity
  double friction = 0;       // dissipated by Coulomb slip (disc-disc and disc-wall), and the
                             // shear springs of contacts that open
  double local_damping = 0;  // dissipated by local damping
  double viscous = 0;        // dissipated by contact dashpots
  double bond_break = 0;     // strain energy released by broken bonds
};

// At this instant [J].
struct StoredEnergy {
  double kinetic_translation = 0, kinetic_rotation = 0;
  double strain_contacts = 0;  // linear springs of disc-disc contacts and contact bonds
  double strain_bonds = 0;     // parallel bonds
  double strain_walls = 0;     // disc-wall springs
  double total() const {
    return kinetic_translation + kinetic_rotation + strain_contacts + strain_bonds + strain_walls;
  }
};

StoredEnergy stored_energy(const Model& m);

// (boundary_work + body_work) - (now - start) - (friction + local_damping + viscous +
// bond_break): zero for an exact integration [J].
double energy_balance_error(const EnergyLedger& e, const StoredEnergy& start,
                            const StoredEnergy& now);

}  // namespace rockcut
