// rockcut: the pick outline of Fig. 5 as rigid walls (segments and one arc).
// Pure geometry: no engine state; the caller adds the walls and sets their velocity.
#pragma once
#include <vector>

#include "engine/walls.hpp"

namespace rockcut {

// Frame: the rock's free top surface is y = 0 with rock below, the pick cuts
// along +x and enters through the rock's left face. The pick axis points from
// the shank to the tip along (cos phi, -sin phi): the tip leads and dips into
// the rock, the shank trails up and behind.
struct PickParams {
  double cone_angle = 1.3089969389957472;    // included tip angle theta [rad] (75 deg)
  double attack_angle = 0.6981317007977318;  // axis against +x, phi [rad] (40 deg)
  double corner_radius = 0.0;                // tip arc r [m]; 0 = sharp apex
  double shank_diameter = 0.020;             // d [m]; the flanks widen to it
  double shank_length = 0.030;               // length of the parallel shank sides [m]
  double cut_depth = 0.015;                  // h [m]: the lowest point is at y = -h
  double tip_x = 0.0;                        // x of the lowest point [m]
  double kn = 1e10, ks = 1e10;               // wall stiffness [N/m]
  double mu = 0.0;                           // pick-rock friction coefficient
};

struct PickPoint {
  double x = 0, y = 0;  // [m]
};

// Key points of the outline, all in the frame above [m].
struct PickGeometry {
  double clearance = 0;           // lower flank against the cut surface, phi - theta/2 [rad]
  double rake = 0;                // front flank against the cut normal, pi/2 - phi - theta/2 [rad]
  PickPoint apex;                 // where the two flank lines meet (virtual for r > 0)
  PickPoint centre;               // tip arc centre (= apex for r = 0)
  PickPoint lower_tangent;        // end of the arc on the lower flank
  PickPoint front_tangent;        // end of the arc on the front flank
  PickPoint lower_heel;           // lower flank end, where the width reaches d
  PickPoint front_heel;           // front flank end
  PickPoint lower_back;           // end of the lower shank side
  PickPoint front_back;           // end of the front shank side
  PickPoint lowest;               // lowest point of the outline: (tip_x, -h)
  double arc_a0 = 0, arc_a1 = 0;  // arc span, counter-clockwise from a0 to a1 [rad]
  double flank_length = 0;        // along each flank from the apex to its heel [m]
};

// Checks the parameters (throws std::runtime_error naming the bad value) and
// returns the key points. Requires 0 < theta < pi, clearance >= 0 (else the
// lowest point would not be the tip), and the arc to fit on the flanks.
PickGeometry pick_geometry(const PickParams& pp);

// The pick as walls, counter-clockwise (pick body on the left of each segment):
// tip arc (only for r > 0), front flank, front shank side, back, lower shank
// side, lower flank. Every wall gets the given group and zero velocity.
std::vector<Wall> make_pick(const PickParams& pp, int group);

// Closed outline polygon for drawing, counter-clockwise, first point not
// repeated; the arc is split into arc_segments chords.
std::vector<PickPoint> pick_outline(const PickParams& pp, int arc_segments = 16);

// The tip reference point (the lowest point, (tip_x, -h)) after the pick has
// travelled `travel` metres along +x.
PickPoint pick_tip_point(const PickParams& pp, double travel = 0.0);

// Largest x of the outline within the band -h <= y <= 0: the point that meets
// a vertical entry face first. For positive rake it is the arc's foremost point.
double pick_leading_x(const PickParams& pp);

// Penetration after `travel` metres of motion: the distance travelled since the
// leading point crossed the entry face x = x_entry (geometric first contact),
// 0 before. The engine may instead stamp first contact from its contact list.
double pick_penetration(const PickParams& pp, double x_entry, double travel);

}  // namespace rockcut
