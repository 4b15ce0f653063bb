// rockcut: walls as line cells (results.xdmf draws the walls and the pick outline with
// them): a segment is one line, an arc a chain of short lines.
#pragma once
#include <cstdint>
#include <vector>

#include "engine/walls.hpp"

namespace rockcut {

// The cells of the outline: node pairs (connectivity) and each cell's wall group. It
// depends only on the walls' shapes and spans, so it holds for every frame of a run.
struct WallOutline {
  std::vector<int64_t> connectivity;  // 2 node indices per cell
  std::vector<int32_t> group;         // per cell
  size_t nodes = 0;
};
WallOutline wall_outline_layout(const std::vector<Wall>& walls);

// The nodes of the outline at the walls' present positions: x0, y0, x1, y1, ... [m].
std::vector<double> wall_outline_nodes(const std::vector<Wall>& walls);

}  // namespace rockcut
