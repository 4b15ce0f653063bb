// rockcut: the hot loops of a step over plain arrays: the pair kernels (unbonded
// contacts, contact bonds, parallel bonds) and the gather + integration of the discs.
//
// engine/step_kernels.cpp is compiled once per instruction set (baseline x86-64, AVX2,
// AVX-512; engine/CMakeLists.txt) and kernels() picks the widest the CPU has at the first
// call, or the one ROCKCUT_ISA names (baseline, avx2, avx512). Every ISA computes the
// same bits: the loops evaluate independent pairs or discs in SIMD lanes, with no FMA
// contraction (-ffp-contract=off) and no reduction but max, so the vector width changes
// no rounding. The arrays do not alias; no allocation or virtual call happens inside.
#pragma once
#include <cstddef>
#include <cstdint>

namespace rockcut::simd {

// A disc's position and velocity, packed into one cache line as two lane vectors: the
// pair kernels read them, and the disc pass updates all three degrees of freedom as the
// lanes of one vector. Written from the ParticleState arrays when the engine starts,
// rebuilds or finds the step count changed under it, and by every disc pass after.
struct alignas(64) DiscHot {
  double x, y, theta, r;   // [m], [m], [rad], [m]
  double vx, vy, w, zero;  // [m/s], [m/s], [rad/s], 0
};

constexpr uint32_t kDoublesPerRecord = sizeof(DiscHot) / sizeof(double);
static_assert(kDoublesPerRecord == 8, "a record is one scaled load away from its offset");

// The force and torque a pair puts on one of its discs (an "end": pair k's are 2k, on i,
// and 2k + 1, on j), laid out so that the gather adds one record a contact.
struct alignas(32) EndForce {
  double fx, fy, t, pad;
};

// Disc state read by the pair kernels.
struct DiscArrays {
  const DiscHot* hot;
};

// Packs discs [begin, end) of the ParticleState arrays into their DiscHot records.
struct DiscSource {
  const double *x, *y, *theta, *r, *vx, *vy, *w;
};
// ... and back, with the disc pass's forces: the ParticleState arrays the rest of the
// program reads (written by the disc pass from its columns, four discs a store).
struct DiscSink {
  double *x, *y, *theta, *vx, *vy, *w, *fx, *fy, *t;
};

// One range of the pair list: persistent forces, outputs, and per-pair constants.
struct PairArrays {
  // The pairs' discs as offsets of their records in DiscArrays::hot, in doubles (index x 8,
  // kDoublesPerRecord): the address is then one scaled load, where a disc index cost a
  // shift and an add per lane. ContactList::i, j keep the indices.
  const uint32_t *i, *j;
  double *fn, *fs;               // linear springs (contact or contact bond) [N]
  double *pb_fn, *pb_fs, *pb_m;  // parallel bond [N], [N m]
  double *fx, *fy;               // force on j [N]
  EndForce* ends;                // both ends' force and torque, for the gather
  uint8_t* state;                // PairState bits of this evaluation
  uint8_t* broke;                // bond lists: kernels::BreakKind of this step
};

// Constants of the pair laws. One material: the scalars; else per-pair arrays.
struct PairLaw {
  double kn = 0, ks = 0, mu = 0;  // series stiffnesses [N/m], friction
  const double *kn_k = nullptr, *ks_k = nullptr, *mu_k = nullptr;
  const double *cn = nullptr, *cs = nullptr;  // viscous 2 beta sqrt(m k) [N s/m]
  const double *tn = nullptr, *ts = nullptr;  // bond strengths [N] or [Pa]
  // Parallel bonds: kernels::ParallelBondConsts per bond, as arrays.
  const double *rbar = nullptr, *area = nullptr, *inertia = nullptr;
  const double *kn_area = nullptr, *ks_area = nullptr, *kn_inertia = nullptr;
  double dt = 0;  // [s]
};

// Per-pair energy of the step, written when accounting is on (else null) [J].
struct PairEnergy {
  double* friction = nullptr;  // slip, and shear springs let go when a contact opens
  double* viscous = nullptr;   // contact dashpots
};

struct PairVariant {
  bool one_material = true, viscous = false, energy = false;
};

// The gather and the centred-difference update of discs [begin, end).
struct DiscUpdate {
  // The ends of disc q's pairs, as offsets in doubles from ends, in ascending partner id
  // (those where q is j first, then those where q is i): every sum has one order whatever
  // the disc order, 12f891a's. Four discs a block: block b's entries are
  // offsets[start[b] .. start[b + 1]), entry 4 t + l being end t of disc 4 b + l, and
  // each run is padded with the offset of a -0.0 record to the block's even length.
  const uint32_t *start, *offsets;
  const EndForce* ends;    // pair outputs
  double *wfx, *wfy, *wt;  // wall forces of the step, cleared here
  const double *m, *inv_m, *inv_i;
  const uint8_t* fix;
  const double *x_ref, *y_ref;  // positions at the last rebuild
  double dt, gx, gy, alpha;
  double dt_kick;  // the velocities' step: the mean of this step's dt and the last one's
  double* damping_work = nullptr;  // per disc, when accounting is on [J]
  double* body_work = nullptr;     // per disc, when accounting is on [J]
  DiscHot* hot = nullptr;          // the packed records: read and updated
  DiscSink sink{};                 // the arrays written back, the forces before damping
};

struct DiscVariant {
  bool walls = false, damping = false, gravity = false, energy = false;
};

struct KernelSet {
  const char* isa;
  void (*pack)(const DiscSource&, DiscHot* out, size_t begin, size_t end);
  // Each returns the number of bonds that broke (contacts: 0).
  size_t (*contacts)(const DiscArrays&, const PairArrays&, const PairLaw&, const PairEnergy&,
                     size_t begin, size_t end, PairVariant);
  size_t (*contact_bonds)(const DiscArrays&, const PairArrays&, const PairLaw&, const PairEnergy&,
                          size_t begin, size_t end, PairVariant);
  size_t (*parallel_bonds)(const DiscArrays&, const PairArrays&, const PairLaw&, const PairEnergy&,
                           size_t begin, size_t end, PairVariant);
  // Sums the forces of discs [begin, end), damps and integrates them in their packed
  // records and writes their arrays (DiscUpdate::sink); returns the largest squared
  // displacement since the rebuild. begin is a multiple of 4: the plan's blocks.
  double (*discs)(const DiscUpdate&, size_t begin, size_t end, DiscVariant);
};

// The kernels for this CPU (or ROCKCUT_ISA), chosen once.
const KernelSet& kernels();
// The kernels of one ISA by name, or nullptr if this build or CPU lacks it.
const KernelSet* kernels_for(const char* isa);

}  // namespace rockcut::simd
