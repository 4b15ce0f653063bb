// rockcut: the CPU overlay that makes a figure explain itself: caption, legend
// with crack counts, scale bar in mm and, for scalar modes, a colour bar.
#include <algorithm>
#include <cmath>
#include <string>

#include "render/canvas.hpp"
#include "render/colormap.hpp"
#include "render/renderer.hpp"
#include "render/text.hpp"
#include "render/ticks.hpp"

namespace rockcut::render {

namespace {

int font_px(const RenderOptions& o) { return std::clamp(o.height / 42, 11, 26); }

// A scale bar of a nice length near 15% of the scene width, left end at x,
// its bar on baseline y (in the footer, so it never hides data). Returns its right end.
int scale_bar(Image& img, const ViewTransform& v, int x0, int y, int fs, Font& font) {
  const double world_w = (v.scene_x1 - v.scene_x0) / v.s;
  const double len = nice_number(0.15 * world_w, true);
  const int bar = int(std::lround(len * v.s));
  const std::string label = tick_label(len * 1e3, len * 1e3) + " mm";
  fill_rect(img, x0, y - 3, x0 + bar, y + 1, 0x000000);
  fill_rect(img, x0, y - fs / 2 - 2, x0 + 2, y + 1, 0x000000);
  fill_rect(img, x0 + bar - 2, y - fs / 2 - 2, x0 + bar, y + 1, 0x000000);
  font.draw(img, x0 + bar + fs / 2, y, label, fs, 0x000000);
  return x0 + bar + fs + font.text_width(label, fs);
}

// Legend swatches laid out right to left at the baseline of the footer.
struct LegendRow {
  Image& img;
  Font& font;
  int x, base, fs;
  void line_item(const std::string& label, uint32_t rgb) {
    x -= font.text_width(label, fs);
    font.draw(img, x, base, label, fs, 0x000000);
    x -= 6 + 2 * fs;
    draw_line(img, float(x), float(base - fs / 3), float(x + 2 * fs), float(base - fs / 3),
              std::max(2.f, fs / 6.f), rgb);
    x -= fs;
  }
  void box_item(const std::string& label, uint32_t rgb) {
    x -= font.text_width(label, fs);
    font.draw(img, x, base, label, fs, 0x000000);
    x -= 6 + fs;
    fill_rect(img, x, base - fs + 2, x + fs, base + 2, rgb);
    stroke_rect(img, x, base - fs + 2, x + fs, base + 2, 0x606060);
    x -= fs;
  }
};

void colour_bar(Image& img, const FrameData& f, const RenderOptions& o, const ViewTransform& v,
                int fs, Font& font) {
  const std::vector<float>* s = mode_scalar(f, o.mode);
  if (!s) return;
  float lo, hi;
  colour_range(*s, o, &lo, &hi);
  // Displacement reads in mm; speed in m/s; bonds as counts.
  const double k = o.mode == ColourMode::kDisplacement ? 1e3 : 1.0;
  // Name and unit on two lines, so the title fits the narrow band.
  const char* title = o.mode == ColourMode::kDisplacement ? "displacement"
                      : o.mode == ColourMode::kSpeed      ? "speed"
                                                          : "broken";
  const char* unit = o.mode == ColourMode::kDisplacement ? "[mm]"
                     : o.mode == ColourMode::kSpeed      ? "[m/s]"
                                                         : "bonds";
  const int x0 = v.scene_x1 + fs / 2, bw = std::max(12, fs);
  const int y0 = v.scene_y0 + 4 * fs, y1 = v.scene_y1 - 2 * fs;
  if (y1 - y0 < 20) return;
  const int tf = std::max(10, fs * 4 / 5);
  font.draw(img, (v.scene_x1 + o.width) / 2, y0 - fs - tf - 2, title, tf, 0x000000, Align::kCentre);
  font.draw(img, (v.scene_x1 + o.width) / 2, y0 - fs, unit, tf, 0x000000, Align::kCentre);
  for (int y = y0; y < y1; ++y)
    fill_rect(img, x0, y, x0 + bw, y + 1, viridis(float(y1 - 1 - y) / float(y1 - y0 - 1)));
  stroke_rect(img, x0 - 1, y0 - 1, x0 + bw + 1, y1 + 1, 0x000000);
  const std::vector<double> ticks = nice_ticks(lo * k, hi * k, 5);
  const double step = ticks.size() > 1 ? ticks[1] - ticks[0] : (hi - lo) * k;
  for (double t : ticks) {
    const int y = int(std::lround(y1 - 1 - (t - lo * k) / ((hi - lo) * k) * (y1 - y0 - 1)));
    fill_rect(img, x0 + bw, y, x0 + bw + 5, y + 1, 0x000000);
    font.draw(img, x0 + bw + 8, y + fs / 3, tick_label(t, step), std::max(10, fs * 4 / 5),
              0x000000);
  }
}

}  // namespace

void Renderer::draw_overlay(Image& img, const FrameData& f, const RenderOptions& o,
                            const ViewTransform& v) {
  Font& font = Font::thread_default();
  const int fs = font_px(o);
  colour_bar(img, f, o, v, fs, font);
  // Footer, two rows: caption; then scale bar on the left and legend on the right.
  fill_rect(img, 0, v.scene_y1, o.width, o.height, 0xFFFFFF);
  fill_rect(img, 0, v.scene_y1, o.width, v.scene_y1 + 1, 0xA0A0A0);
  const int row_h = (o.height - v.scene_y1) / 2;
  font.draw(img, fs / 2, v.scene_y1 + row_h / 2 + fs / 2, f.caption, fs, 0x000000);
  const int base = v.scene_y1 + row_h + row_h / 2 + fs / 2 - 2;
  scale_bar(img, v, fs / 2, base, fs, font);
  LegendRow row{img, font, o.width - fs / 2, base, fs};
  if (o.show_cracks) {
    size_t nt = 0;
    for (const CrackMark& c : f.cracks) nt += c.type == 0;
    row.line_item("shear crack (" + std::to_string(f.cracks.size() - nt) + ")", o.shear_colour);
    row.line_item("tensile crack (" + std::to_string(nt) + ")", o.tensile_colour);
  }
  bool has_pick = false;
  for (const std::string& g : f.wall_group_names) has_pick |= g == "pick";
  if (o.show_walls && has_pick) row.box_item("pick", o.pick_colour);
  if (o.show_discs && o.mode == ColourMode::kFragment) {
    // On the caption row, right: the crack legend fills the second row.
    LegendRow top{img, font, o.width - fs / 2, v.scene_y1 + row_h / 2 + fs / 2, fs};
    top.box_item("fragment", fragment_colour(1));
    top.box_item("rock body", o.rock_colour);
    top.box_item("crushed", o.crushed_colour);
  }
}

}  // namespace rockcut::render
