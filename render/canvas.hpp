// rockcut: CPU drawing on an Image (overlays, plots): rectangles, anti-aliased
// thick lines, markers. Coordinates in pixels, origin top-left.
#pragma once
#include <cstdint>

#include "render/image.hpp"

namespace rockcut::render {

// Blends colour rgb with coverage a in [0, 1] into pixel (x, y), clipped.
void blend_pixel(Image& img, int x, int y, uint32_t rgb, float a);
// Fills [x0, x1) x [y0, y1), clipped.
void fill_rect(Image& img, int x0, int y0, int x1, int y1, uint32_t rgb, float a = 1.f);
// One-pixel rectangle outline around [x0, x1) x [y0, y1).
void stroke_rect(Image& img, int x0, int y0, int x1, int y1, uint32_t rgb);
// Anti-aliased line of width w [px] with round caps.
void draw_line(Image& img, float x0, float y0, float x1, float y1, float w, uint32_t rgb);
// Filled anti-aliased disc of radius r [px].
void fill_circle(Image& img, float cx, float cy, float r, uint32_t rgb);

}  // namespace rockcut::render
