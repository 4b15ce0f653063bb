// rockcut: persistent disc-disc and disc-wall contact lists.
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

#include "engine/state.hpp"

namespace rockcut {

// What the last force evaluation of a pair found, for the timestep estimate (bits).
enum PairState : uint8_t {
  kPairIdle = 0,      // not evaluated since the last rebuild, or out of contact
  kPairTouching = 1,  // the linear contact springs carried force (or a contact bond held)
  kPairBondStiff = 2  // a parallel bond held: its stiffness k_n A counts
};

// Every disc pair the step evaluates, as two lists in one container:
//   [0, bonded)       the bonds intact at the last rebuild, sorted by (i, j): the bond
//                     kernel's list. A bond that breaks stays until the next rebuild,
//                     its lane running the unbonded law (its strengths are NaN to the
//                     kernel), so a break does not re-plan the step.
//   [bonded, size())  unbonded pairs closer than r_i + r_j + skin at the last rebuild,
//                     sorted by (i, j): the contact kernel's list
// i is the disc with the lower ParticleState::id, so every pair has one orientation
// whatever the internal disc order. The normal and shear force (and a parallel bond's
// force and moment) persist from step to step; a rebuild moves a broken bond's pair to
// the unbonded list with its forces. fx ... state are the last evaluation's output.
struct ContactList {
  std::vector<uint32_t> i, j;
  std::vector<double> fn;            // normal force, compression positive [N]
  std::vector<double> fs;            // shear force along t = (-n_y, n_x) [N]
  std::vector<int32_t> bond;         // index into BondState, -1 if none
  std::vector<double> pb_fn, pb_fs;  // parallel bond normal and shear force [N]
  std::vector<double> pb_m;          // parallel bond moment [N m]
  std::vector<double> fx, fy;        // force on j (on i it is minus this) [N]
  std::vector<uint8_t> state;        // PairState bits
  size_t bonded = 0;                 // the bond list is [0, bonded)

  template <class F>
  void for_each_field(F&& f) {
    fields(*this, f);
  }
  template <class F>
  void for_each_field(F&& f) const {
    fields(*this, f);
  }

  size_t size() const { return i.size(); }
  void resize(size_t n);
  // True when the last evaluation found the pair carrying force.
  bool active(size_t k) const { return state[k] != kPairIdle; }

 private:
  template <class S, class F>
  static void fields(S& s, F& f) {
    f("i", s.i);
    f("j", s.j);
    f("fn", s.fn);
    f("fs", s.fs);
    f("bond", s.bond);
    f("pb_fn", s.pb_fn);
    f("pb_fs", s.pb_fs);
    f("pb_m", s.pb_m);
    f("fx", s.fx);
    f("fy", s.fy);
    f("state", s.state);
  }
};

// True when pair k holds an intact bond (every such pair is in the bond list).
inline bool holds_bond(const ContactList& c, const BondState& b, size_t k) {
  return c.bond[k] >= 0 && size_t(c.bond[k]) < b.size() && b.intact[c.bond[k]];
}

// Disc-wall pairs within the cutoff, sorted by (disc id, wall).
struct WallContactList {
  std::vector<uint32_t> p, w;
  std::vector<double> fn, fs;  // [N]

  template <class F>
  void for_each_field(F&& f) {
    fields(*this, f);
  }
  template <class F>
  void for_each_field(F&& f) const {
    fields(*this, f);
  }
  size_t size() const { return p.size(); }

 private:
  template <class S, class F>
  static void fields(S& s, F& f) {
    f("p", s.p);
    f("w", s.w);
    f("fn", s.fn);
    f("fs", s.fs);
  }
};

}  // namespace rockcut
