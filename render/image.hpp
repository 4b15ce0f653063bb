// rockcut: an RGBA8 image in memory, PNG encode/decode and image comparison.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace rockcut::render {

// RGBA, 8 bits a channel, rows top to bottom (row 0 is the top of the picture).
struct Image {
  int width = 0, height = 0;
  std::vector<uint8_t> rgba;  // width * height * 4 bytes

  Image() = default;
  Image(int w, int h, uint32_t fill_rgb = 0xFFFFFF);
  bool empty() const { return width <= 0 || height <= 0; }
  uint8_t* px(int x, int y) { return &rgba[(size_t(y) * width + x) * 4]; }
  const uint8_t* px(int x, int y) const { return &rgba[(size_t(y) * width + x) * 4]; }
  uint32_t rgb(int x, int y) const;  // 0xRRGGBB at (x, y)
};

// Encodes to PNG in memory. zlib_level 0..9 (-1: zlib default); no_filter selects
// PNG_FILTER_NONE instead of libpng's adaptive filtering. Throws on failure.
std::vector<uint8_t> encode_png(const Image& img, int zlib_level, bool no_filter);

// Writes a PNG atomically (io/atomic_file: a temp, fsync, rename; a target that is not a
// regular file is refused). Level 1 + no filter is the measured best trade for crack maps
// (docs/dev/rendering.md). Throws OutputError with the path.
void write_png(const Image& img, const std::string& path, int zlib_level = 1,
               bool no_filter = true);

// Reads an 8-bit RGB(A) or grey PNG into RGBA. Throws with the path on failure.
Image read_png(const std::string& path);

// Difference of two images of the same size.
struct ImageDiff {
  double mean_abs = 0;        // mean |a - b| over all RGB channels [0..255]
  double frac_differing = 0;  // fraction of pixels with any channel off by > tol
  bool same_size = false;
};
ImageDiff compare_images(const Image& a, const Image& b, int tol);

}  // namespace rockcut::render
