// rockcut: panel figures, several frames side by side (the paper's Fig. 10 and 11).
#pragma once
#include <string>
#include <vector>

#include "render/image.hpp"
#include "render/renderer.hpp"

namespace rockcut::render {

// Lays images of one size out in a grid of `columns`, row by row, each under
// its title (sub-caption). Throws if the sizes differ or titles are too many.
Image compose_panel(const std::vector<Image>& images, int columns,
                    const std::vector<std::string>& titles, uint32_t background = 0xFFFFFF);

// Draws every frame with the same world window, so all panels share one scale:
// o.window if set, else the union of the frames' automatic windows. Each panel is
// o.width x o.height and keeps its own caption, legend and scale bar.
Image draw_panels(Renderer& r, const std::vector<FrameData>& frames, const RenderOptions& o,
                  int columns, const std::vector<std::string>& titles);

}  // namespace rockcut::render
