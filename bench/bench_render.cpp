// rockcut: renderer cost per frame: 20,000 discs and 2,000 cracks at 1920x1080,
// draw (GL submit + glFinish), read back (glReadPixels), overlay, PNG encode.
// Run: build/bench/bench_render --benchmark_min_time=1
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

#include "render/image.hpp"
#include "render/renderer.hpp"

using namespace rockcut::render;

namespace {

// A 0.2 m x 0.1 m block of 20,000 discs (radii 0.4..0.6 mm) with a pick and
// 2,000 cracks, like a cut in progress.
FrameData big_frame() {
  FrameData f;
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(0.f, 1.f);
  const int nx = 200, ny = 100;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      f.x.push_back(0.001f * i + 0.0005f * (j % 2));
      f.y.push_back(0.001f * j);
      f.r.push_back(0.0004f + 0.0001f * u(rng));
      f.displacement.push_back(1e-3f * u(rng));
    }
  for (int k = 0; k < 2000; ++k)
    f.cracks.push_back(
        {0.05 + 0.03 * u(rng), 0.08 + 0.02 * u(rng), 3.14 * u(rng), 0.001, k % 4 == 0});
  f.wall_group_names = {"pick"};
  WallOutline a, b, tip;
  tip.is_arc = true, tip.cx = 0.05, tip.cy = 0.087, tip.rho = 0.002, tip.a0 = M_PI,
  tip.a1 = 2 * M_PI;
  a.ax = 0.048, a.ay = 0.087, a.bx = 0.04, a.by = 0.11;
  b.ax = 0.052, b.ay = 0.087, b.bx = 0.06, b.by = 0.11;
  f.walls = {tip, a, b};
  f.caption = "benchmark  20000 discs  2000 cracks";
  return f;
}

RenderOptions hd() {
  RenderOptions o;
  o.width = 1920;
  o.height = 1080;
  return o;
}

void BM_Draw(benchmark::State& st) {
  const FrameData f = big_frame();
  RenderOptions o = hd();
  o.mode = st.range(0) ? ColourMode::kDisplacement : ColourMode::kPlain;
  Renderer r;
  r.render(f, o);  // context and shaders made outside the timing
  for (auto _ : st) benchmark::DoNotOptimize(r.render(f, o));
}
BENCHMARK(BM_Draw)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_ReadBack(benchmark::State& st) {
  const FrameData f = big_frame();
  Renderer r;
  r.render(f, hd());
  Image img;
  for (auto _ : st) {
    r.read_back(img);
    benchmark::DoNotOptimize(img.rgba.data());
  }
}
BENCHMARK(BM_ReadBack)->Unit(benchmark::kMillisecond);

void BM_Overlay(benchmark::State& st) {
  const FrameData f = big_frame();
  const RenderOptions o = hd();
  Renderer r;
  const ViewTransform v = r.render(f, o);
  Image img;
  r.read_back(img);
  for (auto _ : st) Renderer::draw_overlay(img, f, o, v);
}
BENCHMARK(BM_Overlay)->Unit(benchmark::kMillisecond);

// PNG encode: arg 0 = zlib level (-1 default), arg 1 = no filter.
void BM_Png(benchmark::State& st) {
  Renderer r;
  const Image img = r.draw(big_frame(), hd());
  size_t bytes = 0;
  for (auto _ : st) bytes = encode_png(img, int(st.range(0)), st.range(1) != 0).size();
  st.counters["KiB"] = double(bytes) / 1024.0;
}
BENCHMARK(BM_Png)->Args({1, 1})->Args({1, 0})->Args({-1, 0})->Args({-1, 1})->Unit(
    benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
