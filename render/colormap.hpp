// rockcut: colour maps for the disc colour modes.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>

namespace rockcut::render {

// Viridis (perceptually uniform, colour-blind safe), 9 stops, t in [0, 1] -> 0xRRGGBB.
inline uint32_t viridis(float t) {
  static const float s[9][3] = {{68, 1, 84},    {71, 45, 123},  {59, 82, 139},
                                {44, 114, 142}, {33, 145, 140}, {40, 174, 128},
                                {94, 201, 98},  {173, 220, 48}, {253, 231, 37}};
  t = std::clamp(std::isfinite(t) ? t : 0.f, 0.f, 1.f) * 8.f;
  const int i = std::min(int(t), 7);
  const float f = t - float(i);
  uint32_t c = 0;
  for (int k = 0; k < 3; ++k)
    c = (c << 8) | uint32_t(std::lround(s[i][k] + f * (s[i + 1][k] - s[i][k])));
  return c;
}

// A distinct saturated colour per fragment id >= 1: hues spaced by the golden
// angle so neighbouring ids differ, two lightness levels alternating.
inline uint32_t fragment_colour(int id) {
  const float h = std::fmod(float(id) * 137.508f, 360.f) / 60.f;
  const float v = (id % 2) ? 0.85f : 0.65f, sat = 0.75f;
  const float c = v * sat, x = c * (1.f - std::fabs(std::fmod(h, 2.f) - 1.f)), m = v - c;
  float r = 0, g = 0, b = 0;
  switch (int(h) % 6) {
    case 0:
      r = c, g = x;
      break;
    case 1:
      r = x, g = c;
      break;
    case 2:
      g = c, b = x;
      break;
    case 3:
      g = x, b = c;
      break;
    case 4:
      r = x, b = c;
      break;
    default:
      r = c, b = x;
      break;
  }
  auto q = [m](float u) { return uint32_t(std::lround((u + m) * 255.f)); };
  return (q(r) << 16) | (q(g) << 8) | q(b);
}

}  // namespace rockcut::render
