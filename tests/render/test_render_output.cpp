// rockcut: renderer outputs: movies through ffmpeg, the PNG fallback, the
// asynchronous writer, panel figures, snapshots of core state.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "render/async_writer.hpp"
#include "render/movie.hpp"
#include "render/panel.hpp"
#include "render/renderer.hpp"
#include "render/snapshot.hpp"
#include "tests/support/render_scene.hpp"

using namespace rockcut::render;

namespace {

bool exists(const std::string& p) {
  struct stat st;
  return stat(p.c_str(), &st) == 0;
}

RenderOptions movie_options() {
  RenderOptions o;
  o.width = 161;  // odd on purpose: the pad filter must make it even
  o.height = 120;
  return o;
}

// Frame count of a movie read back with ffprobe; -1 if it cannot be read.
int probe_frames(const std::string& path) {
  const std::string cmd =
      "ffprobe -v error -count_frames -select_streams v:0 -show_entries "
      "stream=nb_read_frames -of csv=p=0 '" +
      path + "'";
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return -1;
  int n = -1;
  if (std::fscanf(p, "%d", &n) != 1) n = -1;
  pclose(p);
  return n;
}

}  // namespace

TEST(RenderMovie, FrameCountReadBack) {
  if (find_executable("ffmpeg").empty() || find_executable("ffprobe").empty())
    GTEST_SKIP() << "ffmpeg/ffprobe not installed";
  const std::string path = test::out_dir() + "/render_movie.mp4";
  std::remove(path.c_str());
  Renderer r;
  RenderOptions o = movie_options();
  FrameData f = test::small_scene();
  {
    MovieWriter m(path, o.width, o.height);
    EXPECT_TRUE(m.using_ffmpeg());
    for (int k = 0; k < 7; ++k) {
      f.cracks[0].x += 0.0005;  // something moves
      m.add(r.draw(f, o));
    }
    EXPECT_FALSE(exists(path));  // still under its temporary name
    const MovieStatus s = m.finish();
    EXPECT_TRUE(s.ok) << s.message;
    EXPECT_TRUE(s.used_ffmpeg);
  }
  EXPECT_TRUE(exists(path));
  EXPECT_FALSE(exists(path + ".tmp." + std::to_string(getpid())));
  EXPECT_EQ(probe_frames(path), 7);
}

TEST(RenderMovie, MissingFfmpegWritesPngFrames) {
  const std::string path = test::out_dir() + "/render_nompeg.mp4";
  MovieOptions mo;
  mo.ffmpeg = "/nonexistent/ffmpeg";
  Renderer r;
  const RenderOptions o = movie_options();
  MovieWriter m(path, o.width, o.height, mo);
  EXPECT_FALSE(m.using_ffmpeg());
  for (int k = 0; k < 3; ++k) m.add(r.draw(test::small_scene(), o));
  const MovieStatus s = m.finish();
  EXPECT_TRUE(s.ok);
  EXPECT_FALSE(s.used_ffmpeg);
  EXPECT_EQ(s.frames, 3);
  EXPECT_EQ(s.output, test::out_dir() + "/render_nompeg_frames");
  EXPECT_NE(s.message.find("/nonexistent/ffmpeg"), std::string::npos) << s.message;
  EXPECT_NE(s.message.find("not found"), std::string::npos) << s.message;
  const Image back = read_png(s.output + "/frame_000002.png");
  EXPECT_EQ(back.width, o.width);
  EXPECT_FALSE(exists(path));
}

TEST(RenderMovie, WrongFrameSizeThrows) {
  MovieOptions mo;
  mo.ffmpeg = "/nonexistent/ffmpeg";
  MovieWriter m(test::out_dir() + "/render_badsize.mp4", 32, 32, mo);
  EXPECT_THROW(m.add(Image(16, 16)), std::runtime_error);
}

TEST(RenderAsync, WritesEveryFrameOffThread) {
  AsyncWriterOptions ao;
  ao.capacity = 2;
  AsyncFrameWriter w(ao);
  const RenderOptions o = movie_options();
  const std::string base = test::out_dir() + "/render_async_";
  for (int k = 0; k < 5; ++k) {
    FrameData f = test::small_scene();  // the caller's copy; moved into the queue
    w.submit(std::move(f), o, base + std::to_string(k) + ".png");
    EXPECT_LE(w.pending(), ao.capacity);
  }
  const AsyncWriterResult res = w.finish();
  EXPECT_EQ(res.frames, 5u);
  EXPECT_TRUE(res.errors.empty()) << res.errors.front();
  // Drawn on the worker's own context: the same picture as on this thread.
  Renderer r;
  const ImageDiff d = compare_images(read_png(base + "4.png"), r.draw(test::small_scene(), o), 0);
  EXPECT_EQ(d.frac_differing, 0.0);
}

TEST(RenderAsync, ErrorsAreCollected) {
  AsyncFrameWriter w;
  RenderOptions o = movie_options();
  w.submit(test::small_scene(), o, "/nonexistent-dir/a.png");
  const AsyncWriterResult res = w.finish();
  ASSERT_EQ(res.errors.size(), 1u);
  EXPECT_NE(res.errors[0].find("/nonexistent-dir/a.png"), std::string::npos);
}

// A run flushes before each checkpoint: every frame submitted before it is on disk when
// flush returns, and a failed one is reported with its file.
TEST(RenderAsync, FlushWaitsForEveryFrameAndReportsFailures) {
  AsyncFrameWriter w;
  const RenderOptions o = movie_options();
  const std::string base = test::out_dir() + "/render_flush_";
  for (int k = 0; k < 3; ++k) {
    std::remove((base + std::to_string(k) + ".png").c_str());
    w.submit(test::small_scene(), o, base + std::to_string(k) + ".png");
  }
  w.flush();
  for (int k = 0; k < 3; ++k) EXPECT_TRUE(exists(base + std::to_string(k) + ".png")) << k;
  EXPECT_FALSE(w.failed());
  w.submit(test::small_scene(), o, "/nonexistent-dir/b.png");
  w.flush();
  EXPECT_TRUE(w.failed());
  EXPECT_NE(w.first_error().find("/nonexistent-dir/b.png"), std::string::npos);
}

// A movie of a run that failed is not left looking complete: destroyed without finish(),
// the writer stops ffmpeg and removes its temp.
TEST(RenderMovie, AbandonedMovieLeavesNothing) {
  if (find_executable("ffmpeg").empty()) GTEST_SKIP() << "ffmpeg not installed";
  const std::string path = test::out_dir() + "/render_abandoned.mp4";
  std::remove(path.c_str());
  Renderer r;
  const RenderOptions o = movie_options();
  {
    MovieWriter m(path, o.width, o.height);
    for (int k = 0; k < 3; ++k) m.add(r.draw(test::small_scene(), o));
  }
  EXPECT_FALSE(exists(path));
  EXPECT_FALSE(exists(path + ".tmp." + std::to_string(getpid())));
}

TEST(RenderPanel, SharedScaleAndTitles) {
  Renderer r;
  RenderOptions o = movie_options();
  std::vector<FrameData> frames(4, test::small_scene());
  frames[3].x[0] -= 0.01f;  // one frame is wider: all panels take its window
  const Image p = draw_panels(r, frames, o, 2, {"r = 0 mm", "r = 1 mm", "r = 2 mm", "r = 3 mm"});
  EXPECT_GT(p.width, 2 * o.width);
  EXPECT_GT(p.height, 2 * o.height);
  // Panels 0 and 1 show identical frames at the same scale: identical pixels.
  const int gap = 8, title_h = 2 * 12;
  int diff = 0;
  for (int y = 0; y < o.height; ++y)
    for (int x = 0; x < o.width; ++x)
      diff += p.rgb(gap + x, gap + title_h + y) != p.rgb(2 * gap + o.width + x, gap + title_h + y);
  EXPECT_EQ(diff, 0);
  EXPECT_THROW(compose_panel({Image(4, 4), Image(5, 4)}, 2, {}), std::runtime_error);
}

TEST(RenderSnapshot, FromCoreState) {
  rockcut::ParticleState p;
  p.x = {0.0, 0.002};
  p.y = {0.0, 0.0};
  p.r = {0.001, 0.001};
  p.x0 = {0.0, 0.001};
  p.y0 = {0.0, 0.0};
  p.vx = {3.0, 0.0};
  p.vy = {4.0, 0.0};
  rockcut::BondState b;
  b.i = {0};
  b.j = {1};
  b.intact = {0};
  rockcut::CrackEvent c{};
  c.x = 0.001, c.angle = 1.0, c.length = 0.002, c.type = rockcut::CrackType::kShear;
  rockcut::WallSet w;
  w.group_names = {"pick"};
  rockcut::Wall arc;
  arc.shape = rockcut::WallShape::kArc;
  arc.rho = 0.5;
  w.walls = {arc};
  const FrameData f = snapshot(p, b, {c}, w);
  ASSERT_EQ(f.size(), 2u);
  EXPECT_FLOAT_EQ(f.displacement[1], 0.001f);
  EXPECT_FLOAT_EQ(f.speed[0], 5.f);
  EXPECT_EQ(f.broken_bonds, (std::vector<float>{1.f, 1.f}));
  ASSERT_EQ(f.cracks.size(), 1u);
  EXPECT_EQ(f.cracks[0].type, 1);
  EXPECT_TRUE(f.walls[0].is_arc);
  EXPECT_EQ(f.wall_group_names[0], "pick");
  b.j = {7};
  EXPECT_THROW(snapshot(p, b, {c}, w), std::runtime_error);
}
