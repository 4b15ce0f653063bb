// rockcut: a model's initial state as a LAMMPS data file and input script with the
// matching laws (docs/user/lammps.md): gran/hooke/history for the contacts (kn, kt, xmu,
// dampflag), fix nve/sphere disc and fix enforce2d, fix wall/gran/region for the walls,
// fix gravity; bonded models as harmonic bonds of the same topology (for runs in which no
// bond breaks). What a model holds that LAMMPS cannot express is refused, by name.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "engine/model.hpp"

namespace rockcut {

struct LammpsExportOptions {
  double dt = 0;             // fixed timestep of both codes [s] (> 0)
  int64_t steps = 1000;      // run length of the input
  int64_t thermo_every = 1;  // steps between thermo rows (step, time, ke, erot)
  std::string data_name = "data.lmp";
};

struct LammpsExport {
  std::string data;                // the data file
  std::string input;               // the input script (reads data_name)
  std::vector<std::string> notes;  // what differs between the two models, in words
  bool bonded = false;
};

// Throws std::runtime_error naming what cannot be exported (a disc's fixity, local
// damping, walls that are not axis-aligned segments, materials of different contact laws,
// parallel bonds). LAMMPS atom ids are the rockcut ids plus 1. The velocities written are
// those of the model as it stands: rockcut holds them half a step before its positions, so
// pass a model whose velocities were moved to the whole step (export-lammps does).
LammpsExport lammps_export(const Model& m, const LammpsExportOptions& o);

// The thermo rows of a LAMMPS log written by that input: step, time, the kinetic energies
// of translation and rotation at the step, and at the half step after it (rockcut's
// history row of step + 1 holds the latter).
struct LammpsThermo {
  std::vector<double> step, time, ke, erot, ke_half, erot_half;
};
LammpsThermo read_lammps_thermo(const std::string& log_path);

}  // namespace rockcut
