// rockcut: CPU drawing primitives. Lines are drawn by the distance from each
// pixel centre in the bounding box to the segment: simple, exact coverage to half
// a pixel, and fast enough for plots (a few thousand segments).
#include "render/canvas.hpp"

#include <algorithm>
#include <cmath>

namespace rockcut::render {

void blend_pixel(Image& img, int x, int y, uint32_t rgb, float a) {
  if (x < 0 || y < 0 || x >= img.width || y >= img.height || a <= 0.f) return;
  a = std::min(a, 1.f);
  uint8_t* p = img.px(x, y);
  const float c[3] = {float((rgb >> 16) & 255), float((rgb >> 8) & 255), float(rgb & 255)};
  for (int k = 0; k < 3; ++k) p[k] = uint8_t(std::lround(c[k] * a + p[k] * (1.f - a)));
}

void fill_rect(Image& img, int x0, int y0, int x1, int y1, uint32_t rgb, float a) {
  x0 = std::max(x0, 0);
  y0 = std::max(y0, 0);
  x1 = std::min(x1, img.width);
  y1 = std::min(y1, img.height);
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) blend_pixel(img, x, y, rgb, a);
}

void stroke_rect(Image& img, int x0, int y0, int x1, int y1, uint32_t rgb) {
  fill_rect(img, x0, y0, x1, y0 + 1, rgb);
  fill_rect(img, x0, y1 - 1, x1, y1, rgb);
  fill_rect(img, x0, y0, x0 + 1, y1, rgb);
  fill_rect(img, x1 - 1, y0, x1, y1, rgb);
}

void draw_line(Image& img, float x0, float y0, float x1, float y1, float w, uint32_t rgb) {
  const float h = 0.5f * w;
  const int bx0 = int(std::floor(std::min(x0, x1) - h - 1));
  const int bx1 = int(std::ceil(std::max(x0, x1) + h + 1));
  const int by0 = int(std::floor(std::min(y0, y1) - h - 1));
  const int by1 = int(std::ceil(std::max(y0, y1) + h + 1));
  const float dx = x1 - x0, dy = y1 - y0;
  const float len2 = dx * dx + dy * dy;
  for (int y = std::max(by0, 0); y <= std::min(by1, img.height - 1); ++y)
    for (int x = std::max(bx0, 0); x <= std::min(bx1, img.width - 1); ++x) {
      const float px = x + 0.5f - x0, py = y + 0.5f - y0;
      float t = len2 > 0 ? (px * dx + py * dy) / len2 : 0.f;
      t = std::clamp(t, 0.f, 1.f);
      const float ex = px - t * dx, ey = py - t * dy;
      const float d = std::sqrt(ex * ex + ey * ey);
      blend_pixel(img, x, y, rgb, std::clamp(h + 0.5f - d, 0.f, 1.f));
    }
}

void fill_circle(Image& img, float cx, float cy, float r, uint32_t rgb) {
  for (int y = int(cy - r - 1); y <= int(cy + r + 1); ++y)
    for (int x = int(cx - r - 1); x <= int(cx + r + 1); ++x) {
      const float d = std::hypot(x + 0.5f - cx, y + 0.5f - cy);
      blend_pixel(img, x, y, rgb, std::clamp(r + 0.5f - d, 0.f, 1.f));
    }
}

}  // namespace rockcut::render
