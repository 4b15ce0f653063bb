// rockcut: plots on a CPU raster. A plot has a few thousand points; the
// distance-field line of canvas.cpp draws that in milliseconds.
#include "render/plot.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "render/canvas.hpp"
#include "render/text.hpp"
#include "render/ticks.hpp"

namespace rockcut::render {

uint32_t palette_colour(size_t k) {
  // Okabe-Ito.
  static const uint32_t c[] = {0x0072B2, 0xD55E00, 0x009E73, 0xCC79A7,
                               0xE69F00, 0x56B4E9, 0x000000, 0xF0E442};
  return c[k % 8];
}

namespace {

// The frame of a plot: data area in pixels and the data ranges it shows.
struct Axes {
  int x0, y0, x1, y1;  // data area [px]
  double xlo, xhi, ylo, yhi;
  int fs;
  double px(double x) const { return x0 + (x - xlo) / (xhi - xlo) * (x1 - x0); }
  double py(double y) const { return y1 - (y - ylo) / (yhi - ylo) * (y1 - y0); }
};

Axes layout(int w, int h) {
  Axes a{};
  a.fs = std::clamp(h / 40, 11, 28);
  a.x0 = 7 * a.fs;
  a.x1 = w - 2 * a.fs;
  a.y0 = 3 * a.fs;
  a.y1 = h - 4 * a.fs;
  return a;
}

void widen(double& lo, double& hi) {
  if (!(hi > lo)) {
    const double d = lo == 0 ? 1 : std::fabs(lo) * 0.1;
    lo -= d;
    hi += d;
  }
}

// Title, labels, grid, ticks on both axes; x ticks skipped when categorical.
void draw_axes(Image& img, const Axes& a, const std::string& title, const std::string& xl,
               const std::string& yl, bool x_ticks) {
  Font& font = Font::thread_default();
  const std::vector<double> yt = nice_ticks(a.ylo, a.yhi, 6);
  const double ys = yt.size() > 1 ? yt[1] - yt[0] : a.yhi - a.ylo;
  for (double t : yt) {
    const int y = int(std::lround(a.py(t)));
    fill_rect(img, a.x0, y, a.x1, y + 1, 0xE4E4E4);
    fill_rect(img, a.x0 - 6, y, a.x0, y + 1, 0x000000);
    font.draw(img, a.x0 - 10, y + a.fs / 3, tick_label(t, ys), a.fs, 0x000000, Align::kRight);
  }
  if (x_ticks) {
    const std::vector<double> xt = nice_ticks(a.xlo, a.xhi, 7);
    const double xs = xt.size() > 1 ? xt[1] - xt[0] : a.xhi - a.xlo;
    for (double t : xt) {
      const int x = int(std::lround(a.px(t)));
      fill_rect(img, x, a.y0, x + 1, a.y1, 0xE4E4E4);
      fill_rect(img, x, a.y1, x + 1, a.y1 + 6, 0x000000);
      font.draw(img, x, a.y1 + 8 + a.fs, tick_label(t, xs), a.fs, 0x000000, Align::kCentre);
    }
  }
  stroke_rect(img, a.x0, a.y0, a.x1 + 1, a.y1 + 1, 0x000000);
  font.draw(img, (a.x0 + a.x1) / 2, 2 * a.fs, title, a.fs * 5 / 4, 0x000000, Align::kCentre);
  font.draw(img, (a.x0 + a.x1) / 2, img.height - a.fs, xl, a.fs, 0x000000, Align::kCentre);
  font.draw_vertical(img, a.fs * 3 / 2, (a.y0 + a.y1) / 2, yl, a.fs, 0x000000);
}

// Legend box at the top left of the data area.
void draw_legend(Image& img, const Axes& a, const std::vector<std::string>& names,
                 const std::vector<uint32_t>& colours, bool boxes) {
  if (names.empty()) return;
  Font& font = Font::thread_default();
  int tw = 0;
  for (const std::string& n : names) tw = std::max(tw, font.text_width(n, a.fs));
  const int lh = a.fs * 3 / 2, x = a.x0 + a.fs, y = a.y0 + a.fs / 2;
  const int bw = tw + 4 * a.fs, bh = lh * int(names.size()) + a.fs / 2;
  fill_rect(img, x, y, x + bw, y + bh, 0xFFFFFF, 0.9f);
  stroke_rect(img, x, y, x + bw, y + bh, 0x909090);
  for (size_t k = 0; k < names.size(); ++k) {
    const int base = y + lh * int(k + 1) - a.fs / 4;
    if (boxes)
      fill_rect(img, x + a.fs / 2, base - a.fs + 2, x + a.fs * 3 / 2 + 4, base + 1, colours[k]);
    else
      draw_line(img, x + a.fs / 2.f, base - a.fs / 3.f, x + 2.5f * a.fs, base - a.fs / 3.f, 3,
                colours[k]);
    font.draw(img, x + 3 * a.fs, base, names[k], a.fs, 0x000000);
  }
}

// A vertical bar with caps at x from y_lo to y_hi, clipped to the data area; none where the
// two are equal, so that a series can mix points with and without an interval.
void draw_error_bar(Image& img, const Axes& a, double x, double lo, double hi, float lw,
                    uint32_t c) {
  const float px = float(a.px(x)), cap = 1.5f * lw + 2;
  const float top = std::isfinite(hi) ? float(std::max(double(a.y0), a.py(hi))) : float(a.y0);
  const float bottom = std::isfinite(lo) ? float(std::min(double(a.y1), a.py(lo))) : float(a.y1);
  if (!std::isfinite(px) || bottom < top || lo == hi) return;  // lo == hi: no interval
  draw_line(img, px, top, px, bottom, lw, c);
  if (std::isfinite(hi) && a.py(hi) >= a.y0) draw_line(img, px - cap, top, px + cap, top, lw, c);
  if (std::isfinite(lo) && a.py(lo) <= a.y1)
    draw_line(img, px - cap, bottom, px + cap, bottom, lw, c);
}

void check_lengths(const Series& ser) {
  const bool bars_ok = (ser.y_lo.empty() && ser.y_hi.empty()) ||
                       (ser.y_lo.size() == ser.x.size() && ser.y_hi.size() == ser.x.size());
  if (ser.x.size() != ser.y.size() || !bars_ok)
    throw std::runtime_error("plot_lines: series '" + ser.name + "' has " +
                             std::to_string(ser.x.size()) + " x, " + std::to_string(ser.y.size()) +
                             " y and " + std::to_string(ser.y_lo.size()) + "/" +
                             std::to_string(ser.y_hi.size()) + " error-bar values");
}

}  // namespace

Image plot_lines(const PlotSpec& s) {
  double xlo = 1e300, xhi = -1e300, ylo = s.y_from_zero ? 0 : 1e300,
         yhi = s.y_from_zero ? 0 : -1e300;
  size_t points = 0;
  for (const Series& ser : s.series) {
    check_lengths(ser);
    for (size_t i = 0; i < ser.x.size(); ++i) {
      if (!std::isfinite(ser.x[i]) || !std::isfinite(ser.y[i])) continue;
      xlo = std::min(xlo, ser.x[i]), xhi = std::max(xhi, ser.x[i]);
      ylo = std::min(ylo, ser.y[i]), yhi = std::max(yhi, ser.y[i]);
      for (const auto* bar : {&ser.y_lo, &ser.y_hi})
        if (!bar->empty() && std::isfinite((*bar)[i]))
          ylo = std::min(ylo, (*bar)[i]), yhi = std::max(yhi, (*bar)[i]);
      ++points;
    }
  }
  if (points == 0) throw std::runtime_error("plot_lines: '" + s.title + "' has no finite points");
  Axes a = layout(s.width, s.height);
  a.xlo = s.x_max > s.x_min ? s.x_min : xlo;
  a.xhi = s.x_max > s.x_min ? s.x_max : xhi;
  a.ylo = s.y_max > s.y_min ? s.y_min : ylo;
  a.yhi = s.y_max > s.y_min ? s.y_max : yhi + 0.05 * (yhi - ylo);
  widen(a.xlo, a.xhi);
  widen(a.ylo, a.yhi);
  Image img(s.width, s.height, 0xFFFFFF);
  draw_axes(img, a, s.title, s.xlabel, s.ylabel, true);
  std::vector<std::string> names;
  std::vector<uint32_t> colours;
  for (size_t k = 0; k < s.series.size(); ++k) {
    const Series& ser = s.series[k];
    const uint32_t c = ser.colour ? ser.colour : palette_colour(k);
    const float lw = std::max(2.f, a.fs / 7.f);
    for (size_t i = 0; i < ser.x.size(); ++i) {
      const bool ok = std::isfinite(ser.x[i]) && std::isfinite(ser.y[i]);
      if (ok && ser.markers)
        fill_circle(img, float(a.px(ser.x[i])), float(a.py(ser.y[i])), lw * 1.5f, c);
      if (ok && !ser.y_lo.empty())
        draw_error_bar(img, a, ser.x[i], ser.y_lo[i], ser.y_hi[i], lw, c);
      if (!ok || i == 0 || !std::isfinite(ser.x[i - 1]) || !std::isfinite(ser.y[i - 1])) continue;
      draw_line(img, float(a.px(ser.x[i - 1])), float(a.py(ser.y[i - 1])), float(a.px(ser.x[i])),
                float(a.py(ser.y[i])), lw, c);
    }
    if (!ser.name.empty()) names.push_back(ser.name), colours.push_back(c);
  }
  draw_legend(img, a, names, colours, false);
  return img;
}

Image plot_bars(const BarSpec& s) {
  if (s.categories.empty() || s.groups.empty())
    throw std::runtime_error("plot_bars: '" + s.title + "' needs categories and groups");
  double yhi = 0, ylo = 0;
  for (const BarGroup& g : s.groups) {
    if (g.values.size() != s.categories.size())
      throw std::runtime_error("plot_bars: group '" + g.name + "' has " +
                               std::to_string(g.values.size()) + " values for " +
                               std::to_string(s.categories.size()) + " categories");
    for (double v : g.values)
      if (std::isfinite(v)) yhi = std::max(yhi, v), ylo = std::min(ylo, v);
  }
  Axes a = layout(s.width, s.height);
  a.xlo = 0, a.xhi = double(s.categories.size());
  a.ylo = ylo, a.yhi = yhi * 1.1 + (yhi == ylo ? 1 : 0);
  Image img(s.width, s.height, 0xFFFFFF);
  draw_axes(img, a, s.title, s.xlabel, s.ylabel, false);
  Font& font = Font::thread_default();
  const double slot = (a.x1 - a.x0) / double(s.categories.size());
  const double bar = 0.8 * slot / double(s.groups.size());
  std::vector<std::string> names;
  std::vector<uint32_t> colours;
  for (size_t g = 0; g < s.groups.size(); ++g) {
    const uint32_t c = s.groups[g].colour ? s.groups[g].colour : palette_colour(g);
    for (size_t k = 0; k < s.categories.size(); ++k) {
      const double v = s.groups[g].values[k];
      if (!std::isfinite(v)) continue;
      const int x0 = int(std::lround(a.x0 + k * slot + 0.1 * slot + g * bar));
      const int y0 = int(std::lround(a.py(std::max(v, 0.0)))),
                y1 = int(std::lround(a.py(std::min(v, 0.0))));
      fill_rect(img, x0 + 1, y0, int(std::lround(x0 + bar)) - 1, y1 + 1, c);
    }
    names.push_back(s.groups[g].name);
    colours.push_back(c);
  }
  for (size_t k = 0; k < s.categories.size(); ++k)
    font.draw(img, int(a.x0 + (k + 0.5) * slot), a.y1 + 8 + a.fs, s.categories[k], a.fs, 0x000000,
              Align::kCentre);
  draw_legend(img, a, names, colours, true);
  return img;
}

}  // namespace rockcut::render
