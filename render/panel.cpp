// rockcut: panel composition on the CPU (a copy per panel; cheap next to drawing).
#include "render/panel.hpp"

#include <algorithm>
#include <cstring>
#include <stdexcept>

#include "render/text.hpp"

namespace rockcut::render {

Image compose_panel(const std::vector<Image>& images, int columns,
                    const std::vector<std::string>& titles, uint32_t background) {
  if (images.empty()) throw std::runtime_error("compose_panel: no images");
  if (columns < 1)
    throw std::runtime_error("compose_panel: columns must be >= 1, got " + std::to_string(columns));
  if (titles.size() > images.size())
    throw std::runtime_error("compose_panel: " + std::to_string(titles.size()) + " titles for " +
                             std::to_string(images.size()) + " images");
  const int w = images[0].width, h = images[0].height;
  for (const Image& im : images)
    if (im.width != w || im.height != h)
      throw std::runtime_error("compose_panel: images differ in size");
  const int cols = std::min<int>(columns, int(images.size()));
  const int rows = int((images.size() + cols - 1) / cols);
  const int fs = std::clamp(h / 30, 12, 30), title_h = titles.empty() ? 0 : 2 * fs, gap = 8;
  Image out(cols * w + (cols + 1) * gap, rows * (h + title_h) + (rows + 1) * gap, background);
  Font& font = Font::thread_default();
  for (size_t k = 0; k < images.size(); ++k) {
    const int x0 = gap + int(k % cols) * (w + gap);
    const int y0 = gap + int(k / cols) * (h + title_h + gap);
    if (k < titles.size())
      font.draw(out, x0 + w / 2, y0 + title_h * 2 / 3, titles[k], fs, 0x000000, Align::kCentre);
    for (int y = 0; y < h; ++y)
      std::memcpy(out.px(x0, y0 + title_h + y), images[k].px(0, y), size_t(w) * 4);
  }
  return out;
}

Image draw_panels(Renderer& r, const std::vector<FrameData>& frames, const RenderOptions& o,
                  int columns, const std::vector<std::string>& titles) {
  if (frames.empty()) throw std::runtime_error("draw_panels: no frames");
  RenderOptions po = o;
  if (!po.window.valid()) {
    WorldRect u = auto_window(frames[0], o.margin);
    for (const FrameData& f : frames) {
      const WorldRect w = auto_window(f, o.margin);
      u = {std::min(u.x0, w.x0), std::min(u.y0, w.y0), std::max(u.x1, w.x1), std::max(u.y1, w.y1)};
    }
    po.window = u;
  }
  std::vector<Image> images;
  images.reserve(frames.size());
  for (const FrameData& f : frames) images.push_back(r.draw(f, po));
  return compose_panel(images, columns, titles);
}

}  // namespace rockcut::render
