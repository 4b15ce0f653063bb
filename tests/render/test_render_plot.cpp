// rockcut: plots: non-empty, axes drawn, input checked.
#include <gtest/gtest.h>

#include <cmath>

#include "render/plot.hpp"
#include "render/ticks.hpp"
#include "tests/support/render_scene.hpp"

using namespace rockcut::render;

namespace {

size_t count_colour(const Image& img, uint32_t rgb, int tol) {
  size_t n = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const uint32_t c = img.rgb(x, y);
      bool near = true;
      for (int s = 0; s < 24; s += 8)
        near &= std::abs(int((c >> s) & 255) - int((rgb >> s) & 255)) <= tol;
      n += near;
    }
  return n;
}

}  // namespace

TEST(RenderTicks, NiceNumbers) {
  EXPECT_EQ(nice_ticks(0, 10, 6), (std::vector<double>{0, 2, 4, 6, 8, 10}));
  const std::vector<double> t = nice_ticks(0.013, 0.087, 5);
  ASSERT_GE(t.size(), 3u);
  EXPECT_NEAR(t[1] - t[0], 0.02, 1e-12);
  EXPECT_EQ(tick_label(0.5, 0.1), "0.5");
  EXPECT_EQ(tick_label(1500, 500), "1500");
}

TEST(RenderPlot, LinePlotHasAxesAndSeries) {
  PlotSpec s;
  s.title = "Cutting force";
  s.xlabel = "penetration [mm]";
  s.ylabel = "force [kN/m]";
  s.width = 640;
  s.height = 420;
  Series fc{"F_c", {}, {}, 0xD55E00, false}, fn{"F_n", {}, {}, 0x0072B2, true};
  for (int i = 0; i <= 40; ++i) {
    fc.x.push_back(0.05 * i);
    fc.y.push_back(10 + 5 * std::sin(0.5 * i));
    fn.x.push_back(0.05 * i);
    fn.y.push_back(4 + 0.1 * i);
  }
  s.series = {fc, fn};
  const Image img = plot_lines(s);
  ASSERT_EQ(img.width, 640);
  if (std::getenv("ROCKCUT_RENDER_KEEP")) write_png(img, test::out_dir() + "/render_plot.png");
  EXPECT_GT(count_colour(img, 0xD55E00, 40), 300u);  // the series
  EXPECT_GT(count_colour(img, 0x0072B2, 40), 300u);
  // The axes: a full-height black column at the left edge of the data area.
  int best = 0;
  for (int x = 0; x < img.width / 3; ++x) {
    int run = 0;
    for (int y = 0; y < img.height; ++y) run += img.rgb(x, y) == 0x000000;
    best = std::max(best, run);
  }
  EXPECT_GT(best, img.height / 2);
}

TEST(RenderPlot, BarChartGroups) {
  BarSpec b;
  b.title = "Specific energy vs corner radius";
  b.ylabel = "specific energy [MJ/m^3]";
  b.categories = {"0 mm", "1 mm", "2 mm", "3 mm"};
  b.groups = {{"simulated", {1, 2, 3, 4}, 0x0072B2}, {"paper", {1.5, 2.5, 2.8, 4.5}, 0xE69F00}};
  b.width = 640;
  b.height = 420;
  const Image img = plot_bars(b);
  if (std::getenv("ROCKCUT_RENDER_KEEP")) write_png(img, test::out_dir() + "/render_bars.png");
  EXPECT_GT(count_colour(img, 0x0072B2, 4), 2000u);
  EXPECT_GT(count_colour(img, 0xE69F00, 4), 2000u);
  b.groups[1].values.pop_back();
  EXPECT_THROW(plot_bars(b), std::runtime_error);
}

TEST(RenderPlot, BadSeriesThrows) {
  PlotSpec s;
  s.series = {{"bad", {1, 2}, {1}, 0, false}};
  EXPECT_THROW(plot_lines(s), std::runtime_error);
  s.series = {{"empty", {}, {}, 0, false}};
  EXPECT_THROW(plot_lines(s), std::runtime_error);
}

// Error bars: the series' colour above and below each point, the y range widened to hold
// their ends; a non-finite end runs to the edge, and bars of the wrong length are refused.
TEST(RenderPlot, ErrorBarsAreDrawnAndChecked) {
  PlotSpec s;
  s.width = 640;
  s.height = 420;
  s.y_min = -1, s.y_max = 6;  // one frame for both, so that only the bars differ
  Series p{"p", {1, 2, 3}, {1, 1.5, 1}, 0xD55E00, true};
  s.series = {p};
  const size_t plain = count_colour(plot_lines(s), 0xD55E00, 40);
  p.y_lo = {0, 1.0, std::nan("")};
  p.y_hi = {5, 2.0, 2};
  s.series = {p};
  const Image img = plot_lines(s);
  if (std::getenv("ROCKCUT_RENDER_KEEP"))
    write_png(img, test::out_dir() + "/render_error_bars.png");
  // Bars over 5 + 1 + 3 of the 7 units of the 420 px frame: a few hundred pixels.
  EXPECT_GT(count_colour(img, 0xD55E00, 40), plain + 300) << plain;
  s.y_min = s.y_max = 0;  // an automatic range holds the bars' finite ends
  EXPECT_NO_THROW(plot_lines(s));
  p.y_lo.pop_back();
  s.series = {p};
  EXPECT_THROW(plot_lines(s), std::runtime_error);
}
