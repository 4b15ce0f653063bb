// rockcut: renderer tests: golden image, colour modes, input checks.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "render/colormap.hpp"
#include "render/renderer.hpp"
#include "tests/support/render_scene.hpp"

using namespace rockcut::render;

namespace {

const std::string kGolden = std::string(ROCKCUT_TEST_DATA) + "/render_small_scene.png";

RenderOptions small_options() {
  RenderOptions o;
  o.width = 400;
  o.height = 260;
  return o;
}

// Pixel position of disc i's centre in an image drawn with these options.
std::pair<int, int> centre_px(const FrameData& f, const RenderOptions& o, size_t i) {
  const ViewTransform v = fit_view(auto_window(f, o.margin), o);
  return {int(v.px(f.x[i])), int(v.py(f.y[i]))};
}

int channel_gap(uint32_t a, uint32_t b) {
  int g = 0;
  for (int s = 0; s < 24; s += 8)
    g = std::max(g, std::abs(int((a >> s) & 255) - int((b >> s) & 255)));
  return g;
}

}  // namespace

TEST(Render, SizeAndBackground) {
  Renderer r;
  RenderOptions o = small_options();
  o.width = 333;
  o.height = 211;
  const Image img = r.draw(test::small_scene(), o);
  EXPECT_EQ(img.width, 333);
  EXPECT_EQ(img.height, 211);
  EXPECT_EQ(img.rgb(2, 2), 0xFFFFFFu);  // corner: background
}

TEST(Render, MatchesGolden) {
  Renderer r;
  const Image img = r.draw(test::small_scene(), small_options());
  if (std::getenv("ROCKCUT_UPDATE_GOLDEN")) write_png(img, kGolden, 9, false);
  const Image golden = read_png(kGolden);
  const ImageDiff d = compare_images(img, golden, 24);
  if (d.mean_abs > 1.0 || d.frac_differing > 0.005) {
    write_png(img, test::out_dir() + "/render_small_scene_actual.png");
    ADD_FAILURE() << "image differs from " << kGolden << ": mean abs " << d.mean_abs
                  << ", differing fraction " << d.frac_differing
                  << "; actual written to render_small_scene_actual.png";
  }
}

TEST(Render, GoldenComparisonDetectsChange) {
  // The comparison must fail when the picture changes: drop the cracks.
  Renderer r;
  RenderOptions o = small_options();
  o.show_cracks = false;
  o.show_overlay = false;
  const Image a = r.draw(test::small_scene(), o);
  o.show_cracks = true;
  const Image b = r.draw(test::small_scene(), o);
  const ImageDiff d = compare_images(a, b, 24);
  EXPECT_GT(d.frac_differing, 0.0005);
}

TEST(Render, ColourModesAtDiscCentres) {
  Renderer r;
  RenderOptions o = small_options();
  o.show_cracks = false;
  const FrameData f = test::small_scene();
  auto sample = [&](ColourMode m, size_t i) {
    o.mode = m;
    const Image img = r.draw(f, o);
    auto [x, y] = centre_px(f, o, i);
    return img.rgb(x, y);
  };
  EXPECT_LE(channel_gap(sample(ColourMode::kPlain, 13), o.rock_colour), 2);
  EXPECT_LE(channel_gap(sample(ColourMode::kFragment, 2), o.crushed_colour), 2);  // id -1
  EXPECT_LE(channel_gap(sample(ColourMode::kFragment, 13), o.rock_colour), 2);    // id 0
  EXPECT_LE(channel_gap(sample(ColourMode::kFragment, 25), fragment_colour(2)), 2);
  EXPECT_NE(fragment_colour(2), fragment_colour(3));
  // Scalars run 0..max over the frame: disc 39 has the largest displacement.
  EXPECT_LE(channel_gap(sample(ColourMode::kDisplacement, 39), viridis(1.f)), 2);
  EXPECT_LE(channel_gap(sample(ColourMode::kDisplacement, 0), viridis(0.f)), 2);
  EXPECT_LE(channel_gap(sample(ColourMode::kSpeed, 0), viridis(1.f)), 2);
  EXPECT_LE(channel_gap(sample(ColourMode::kBrokenBonds, 12), viridis(0.5f)), 2);  // 2 of 4
  o.scalar_min = 0;
  o.scalar_max = 8;  // a fixed range halves the colour
  EXPECT_LE(channel_gap(sample(ColourMode::kBrokenBonds, 14), viridis(0.5f)), 2);  // 4 of 8
}

TEST(Render, CrackColoursAndPickFill) {
  Renderer r;
  RenderOptions o = small_options();
  o.crack_width_px = 4;
  const FrameData f = test::small_scene();
  const Image img = r.draw(f, o);
  const ViewTransform v = fit_view(auto_window(f, o.margin), o);
  // Cracks: mid-points of the tensile and shear segments.
  EXPECT_LE(channel_gap(img.rgb(int(v.px(0.006)), int(v.py(0.0055))), o.tensile_colour), 8);
  EXPECT_LE(channel_gap(img.rgb(int(v.px(0.0105)), int(v.py(0.007))), o.shear_colour), 8);
  // Inside the pick's outline (the shank between the flanks): filled.
  EXPECT_LE(channel_gap(img.rgb(int(v.px(0.003)), int(v.py(0.0145))), o.pick_colour), 8);
  // Outside it (right of the right flank): background.
  EXPECT_EQ(img.rgb(int(v.px(0.0065)), int(v.py(0.0135))), 0xFFFFFFu);
}

TEST(Render, BadInputIsNamed) {
  Renderer r;
  RenderOptions o = small_options();
  FrameData f = test::small_scene();
  f.fragment.pop_back();
  o.mode = ColourMode::kFragment;
  try {
    r.draw(f, o);
    FAIL() << "expected an exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("fragment"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parse_colour_mode("rainbow"), std::runtime_error);
  EXPECT_EQ(parse_colour_mode("speed"), ColourMode::kSpeed);
  o.width = 0;
  EXPECT_THROW(r.draw(test::small_scene(), o), std::runtime_error);
}

TEST(Render, PngRoundTripAndLevels) {
  Image img(64, 32, 0x336699);
  img.px(5, 7)[0] = 200;
  const std::string path = test::out_dir() + "/render_roundtrip.png";
  write_png(img, path, 1, true);
  const Image back = read_png(path);
  EXPECT_EQ(compare_images(img, back, 0).frac_differing, 0.0);
  EXPECT_FALSE(encode_png(img, -1, false).empty());
  EXPECT_THROW(read_png(path + ".missing"), std::runtime_error);
  EXPECT_THROW(write_png(img, "/nonexistent-dir/x.png"), std::runtime_error);
}
