// rockcut: particle and bond state in structure-of-arrays form.
// Parameters (immutable during a run) live in params.hpp; this is what a step changes.
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

namespace rockcut {

// Fixity flags per disc: a fixed degree of freedom keeps its prescribed velocity.
enum Fixity : uint8_t { kFree = 0, kFixX = 1, kFixY = 2, kFixRot = 4, kFixAll = 7 };

// Disc state, one entry per disc, SI units. Hot arrays first (touched every step).
struct ParticleState {
  std::vector<double> x, y;       // centre position [m]
  std::vector<double> vx, vy;     // velocity at the last half step [m/s]
  std::vector<double> w;          // angular velocity [rad/s]
  std::vector<double> theta;      // accumulated rotation [rad]
  std::vector<double> fx, fy, t;  // force [N] and torque [N m] of the current step
  std::vector<double> r;          // radius [m]
  std::vector<double> inv_m;      // 1 / mass [1/kg]; 0 for infinite mass
  std::vector<double> inv_i;      // 1 / moment of inertia [1/(kg m^2)]
  std::vector<double> m;          // mass [kg]
  std::vector<double> inertia;    // moment of inertia [kg m^2]
  std::vector<double> x0, y0;     // reference position for displacement colouring [m]
  std::vector<uint16_t> mat;      // material index into Params::materials
  std::vector<uint8_t> fix;       // Fixity flags
  std::vector<uint32_t> id;       // stable id (survives removal of floaters)

  size_t size() const { return x.size(); }
  void resize(size_t n);
  // Appends one disc with the given radius and material data; returns its index.
  size_t add(double px, double py, double radius, double density, double thickness,
             uint16_t material);
  // Keeps the discs whose keep[i] is true, in order.
  void compact(const std::vector<char>& keep);
};

// Bond models offered beside plain contacts.
enum class BondModel : uint8_t { kNone = 0, kContact = 1, kParallel = 2 };

// One bond between discs i < j. Strengths are forces for the contact bond [N] and
// stresses for the parallel bond [Pa]. The pb_* fields are the parallel bond's
// incremental force and moment [N], [N m].
struct BondState {
  std::vector<uint32_t> i, j;
  std::vector<double> tn, ts;       // normal (tensile) and shear strength
  std::vector<uint8_t> intact;      // 1 while the bond holds
  std::vector<int64_t> break_step;  // step of the break, -1 while intact
  std::vector<double> pb_fn, pb_fs, pb_m;
  BondModel model = BondModel::kNone;

  size_t size() const { return i.size(); }
  size_t intact_count() const;
};

enum class CrackType : uint8_t { kTensile = 0, kShear = 1 };

// One broken bond: PFC's crack record.
struct CrackEvent {
  int64_t step;
  double time;    // [s]
  double x, y;    // contact point [m]
  double angle;   // orientation of the crack line, perpendicular to the normal [rad]
  double length;  // R_A + R_B (PFC's convention) [m]
  CrackType type;
  uint32_t i, j;       // disc indices
  double energy;       // strain energy released, F_n^2/2K_n + F_s^2/2K_s [J]
  double penetration;  // pick travel since first contact at the break [m]; 0 if no pick
};

}  // namespace rockcut
