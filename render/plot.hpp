// rockcut: line plots and grouped bar charts as images (axes with nice ticks,
// labels, title, legend), drawn on a CPU raster: no GL context needed, so plots
// can be made from any thread and in tools without a renderer.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "render/image.hpp"

namespace rockcut::render {

struct Series {
  std::string name;          // legend entry
  std::vector<double> x, y;  // same length; non-finite points break the line
  uint32_t colour = 0;       // 0xRRGGBB; 0 picks from the palette
  bool markers = false;      // draw a dot at each point too
  // Empty, or one per point: a vertical error bar from y_lo to y_hi (a non-finite end
  // runs to the edge of the plot, e.g. a log scale's interval that reaches 0; equal ends:
  // no bar).
  std::vector<double> y_lo, y_hi;
};

struct PlotSpec {
  std::string title, xlabel, ylabel;  // labels carry their units, e.g. "penetration [mm]"
  std::vector<Series> series;
  int width = 1200, height = 800;                     // [px]
  double x_min = 0, x_max = 0, y_min = 0, y_max = 0;  // max <= min: from the data
  bool y_from_zero = true;                            // include 0 in an automatic y range
};

// Throws if a series' x and y (or its error bars) differ in length or there is nothing to plot.
Image plot_lines(const PlotSpec& spec);

struct BarGroup {
  std::string name;            // legend entry, e.g. "simulated" or "paper"
  std::vector<double> values;  // one per category
  uint32_t colour = 0;
};

struct BarSpec {
  std::string title, xlabel, ylabel;
  std::vector<std::string> categories;  // e.g. "r = 0 mm", "r = 1 mm", ...
  std::vector<BarGroup> groups;
  int width = 1200, height = 800;
};

// Throws if a group has a value count different from the category count.
Image plot_bars(const BarSpec& spec);

// The palette series and bar groups take colours from (colour-blind safe).
uint32_t palette_colour(size_t k);

}  // namespace rockcut::render
