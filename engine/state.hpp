// rockcut: particle and bond state in structure-of-arrays form.
// Parameters (immutable during a run) live in params.hpp; this is what a step changes.
//
// Each container declares its arrays once, in for_each_field(): resize, compaction,
// reordering, memory accounting, checkpoints and the tests' comparisons all walk that
// list (engine/fields.hpp), so a field added there reaches every one of them.
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

namespace rockcut {

// Fixity flags per disc: a fixed degree of freedom keeps its prescribed velocity.
enum Fixity : uint8_t { kFree = 0, kFixX = 1, kFixY = 2, kFixRot = 4, kFixAll = 7 };

// Disc state, one entry per disc, SI units.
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
  // Stable id: the disc's name in every output. The engine may store discs in any order
  // (engine/order.hpp sorts them along a space-filling curve); every sum of the step runs
  // in id order, so the order changes no bit of a result.
  std::vector<uint32_t> id;

  // f(name, vector) for every array, in checkpoint order.
  template <class F>
  void for_each_field(F&& f) {
    fields(*this, f);
  }
  template <class F>
  void for_each_field(F&& f) const {
    fields(*this, f);
  }

  size_t size() const { return x.size(); }
  void resize(size_t n);
  // Appends one disc with the given radius and material data; returns its index.
  size_t add(double px, double py, double radius, double density, double thickness,
             uint16_t material);
  // Keeps the discs whose keep[i] is true, in order.
  void compact(const std::vector<char>& keep);

 private:
  template <class S, class F>
  static void fields(S& s, F& f) {
    f("x", s.x);
    f("y", s.y);
    f("vx", s.vx);
    f("vy", s.vy);
    f("w", s.w);
    f("theta", s.theta);
    f("fx", s.fx);
    f("fy", s.fy);
    f("t", s.t);
    f("r", s.r);
    f("inv_m", s.inv_m);
    f("inv_i", s.inv_i);
    f("m", s.m);
    f("inertia", s.inertia);
    f("x0", s.x0);
    f("y0", s.y0);
    f("mat", s.mat);
    f("fix", s.fix);
    f("id", s.id);
  }
};

// Bond models offered beside plain contacts.
enum class BondModel : uint8_t { kNone = 0, kContact = 1, kParallel = 2 };

// The record of every bond ever installed between discs i and j (indices; the one with
// the lower id first). Strengths are forces for the contact bond [N] and stresses for
// the parallel bond [Pa]. The forces an intact bond carries live with its pair in the
// ContactList (engine/contacts.hpp), where the step reads them.
struct BondState {
  std::vector<uint32_t> i, j;
  std::vector<double> tn, ts;       // normal (tensile) and shear strength
  std::vector<uint8_t> intact;      // 1 while the bond holds
  std::vector<int64_t> break_step;  // step of the break, -1 while intact
  BondModel model = BondModel::kNone;

  template <class F>
  void for_each_field(F&& f) {
    fields(*this, f);
  }
  template <class F>
  void for_each_field(F&& f) const {
    fields(*this, f);
  }

  size_t size() const { return i.size(); }
  size_t intact_count() const;
  // Appends an intact bond between discs i and j with strengths tn, ts.
  void add(uint32_t a, uint32_t b, double tn_, double ts_);

 private:
  template <class S, class F>
  static void fields(S& s, F& f) {
    f("i", s.i);
    f("j", s.j);
    f("tn", s.tn);
    f("ts", s.ts);
    f("intact", s.intact);
    f("break_step", s.break_step);
  }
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
  uint32_t i, j;       // disc indices (i has the lower id)
  double energy;       // strain energy released, F_n^2/2K_n + F_s^2/2K_s [J]
  double penetration;  // pick travel since first contact at the break [m]; 0 if no pick
};

}  // namespace rockcut
