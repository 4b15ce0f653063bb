// rockcut: the small fixed scene shared by the renderer tests.
#pragma once
#include <cmath>
#include <string>

#include "render/frame_view.hpp"

namespace rockcut::render::test {

// 8 x 5 discs of radius 1 mm on a 2 mm grid (block 16 mm x 10 mm), a floor wall,
// an arc wall at the right, a pick (two flanks and a rounded tip) at the top
// left, one tensile and one shear crack. Per-disc data vary with the index.
inline FrameData small_scene() {
  FrameData f;
  for (int j = 0; j < 5; ++j)
    for (int i = 0; i < 8; ++i) {
      const int k = j * 8 + i;
      f.x.push_back(0.001f + 0.002f * i);
      f.y.push_back(0.001f + 0.002f * j);
      f.r.push_back(0.00095f);
      f.fragment.push_back(k < 8 ? -1 : k < 24 ? 0 : 1 + (k % 3));
      f.broken_bonds.push_back(float(k % 5));
      f.displacement.push_back(1e-4f * float(k));  // 0 .. 3.9 mm
      f.speed.push_back(0.01f * float(39 - k));    // 0.39 .. 0 m/s
    }
  f.cracks.push_back({0.006, 0.005, M_PI / 2, 0.002, 0});  // tensile, vertical
  f.cracks.push_back({0.010, 0.007, 0.0, 0.002, 1});       // shear, horizontal
  f.wall_group_names = {"floor", "pick", "side"};
  WallOutline floor;
  floor.ax = -0.001, floor.ay = 0, floor.bx = 0.017, floor.by = 0, floor.group = 0;
  f.walls.push_back(floor);
  WallOutline side;
  side.is_arc = true, side.cx = 0.016, side.cy = 0.005, side.rho = 0.004;
  side.a0 = -M_PI / 3, side.a1 = M_PI / 3, side.group = 2;
  f.walls.push_back(side);
  // Pick: tip arc centred at (2, 12) mm, radius 1 mm, flanks up to y = 16 mm;
  // open at the top (the renderer closes it).
  WallOutline tip;
  tip.is_arc = true, tip.cx = 0.002, tip.cy = 0.012, tip.rho = 0.001, tip.group = 1;
  tip.a0 = M_PI, tip.a1 = 2 * M_PI;
  WallOutline left, right;
  left.ax = 0.001, left.ay = 0.012, left.bx = 0.0, left.by = 0.016, left.group = 1;
  right.ax = 0.003, right.ay = 0.012, right.bx = 0.006, right.by = 0.016, right.group = 1;
  f.walls.push_back(tip);
  f.walls.push_back(left);
  f.walls.push_back(right);
  f.caption = "test scene  r=1 mm  tensile 1  shear 1";
  return f;
}

inline std::string out_dir() {
#ifdef ROCKCUT_TEST_OUT
  return ROCKCUT_TEST_OUT;
#else
  return ".";
#endif
}

}  // namespace rockcut::render::test
