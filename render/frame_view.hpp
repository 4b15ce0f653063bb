// rockcut: the renderer's input, an owning snapshot of what a frame shows.
// This is the boundary between engine and renderer: render/ never sees core's Model.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace rockcut::render {

// One wall, with the geometry conventions of engine/walls.hpp: a segment runs from
// (ax, ay) to (bx, by); an arc is centred at (cx, cy), radius rho, spanning the
// counter-clockwise angles [a0, a1] (rad). group indexes FrameData::wall_group_names.
struct WallOutline {
  bool is_arc = false;
  double ax = 0, ay = 0, bx = 0, by = 0;
  double cx = 0, cy = 0, rho = 0, a0 = 0, a1 = 0;
  int group = 0;
};

// One crack: a segment centred at (x, y) [m], direction angle [rad], full length [m].
struct CrackMark {
  double x = 0, y = 0, angle = 0, length = 0;
  int type = 0;  // 0 tensile, 1 shear
};

// A copyable snapshot of one frame, SI units (metres). Per-disc optional arrays
// are either empty or as long as x.
struct FrameData {
  std::vector<float> x, y, r;       // disc centres and radii [m]
  std::vector<int32_t> fragment;    // -1 crushed, 0 rock body, >0 fragment id
  std::vector<float> broken_bonds;  // count of broken bonds per disc
  std::vector<float> displacement;  // displacement magnitude [m]
  std::vector<float> speed;         // velocity magnitude [m/s]
  std::vector<CrackMark> cracks;
  std::vector<WallOutline> walls;  // the group named "pick" is drawn filled
  std::vector<std::string> wall_group_names;
  std::string caption;  // e.g. "rock5  r=2 mm  penetration 1.0 mm"

  size_t size() const { return x.size(); }
};

}  // namespace rockcut::render
