// rockcut: PNG I/O with libpng and image comparison.
#include "render/image.hpp"

#include <png.h>
#include <zlib.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <stdexcept>

#include "io/atomic_file.hpp"

namespace rockcut::render {

Image::Image(int w, int h, uint32_t fill_rgb) : width(w), height(h) {
  if (w <= 0 || h <= 0)
    throw std::runtime_error("Image: bad size " + std::to_string(w) + "x" + std::to_string(h));
  rgba.resize(size_t(w) * h * 4);
  const uint8_t c[4] = {uint8_t(fill_rgb >> 16), uint8_t(fill_rgb >> 8), uint8_t(fill_rgb), 255};
  for (size_t i = 0; i < rgba.size(); i += 4) std::memcpy(&rgba[i], c, 4);
}

uint32_t Image::rgb(int x, int y) const {
  const uint8_t* p = px(x, y);
  return (uint32_t(p[0]) << 16) | (uint32_t(p[1]) << 8) | p[2];
}

namespace {

void png_error_fn(png_structp, png_const_charp msg) { throw std::runtime_error(msg); }
void png_warn_fn(png_structp, png_const_charp) {}

void png_append(png_structp png, png_bytep data, png_size_t n) {
  auto* out = static_cast<std::vector<uint8_t>*>(png_get_io_ptr(png));
  out->insert(out->end(), data, data + n);
}

}  // namespace

std::vector<uint8_t> encode_png(const Image& img, int zlib_level, bool no_filter) {
  if (img.empty()) throw std::runtime_error("encode_png: empty image");
  std::vector<uint8_t> out;
  png_structp png =
      png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, png_error_fn, png_warn_fn);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!info) throw std::runtime_error("encode_png: libpng allocation failed");
  try {
    png_set_write_fn(png, &out, png_append, nullptr);
    png_set_compression_level(png, zlib_level < 0 ? Z_DEFAULT_COMPRESSION : zlib_level);
    if (no_filter) png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_NONE);
    // Alpha is always opaque here, so RGB saves a quarter of the bytes.
    png_set_IHDR(png, info, img.width, img.height, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_write_info(png, info);
    png_set_filler(png, 0, PNG_FILLER_AFTER);
    for (int y = 0; y < img.height; ++y) png_write_row(png, const_cast<png_bytep>(img.px(0, y)));
    png_write_end(png, nullptr);
  } catch (...) {
    png_destroy_write_struct(&png, &info);
    throw;
  }
  png_destroy_write_struct(&png, &info);
  return out;
}

void write_png(const Image& img, const std::string& path, int zlib_level, bool no_filter) {
  const std::vector<uint8_t> bytes = encode_png(img, zlib_level, no_filter);
  write_file_atomic(path, std::string(bytes.begin(), bytes.end()));
}

Image read_png(const std::string& path) {
  png_image pi;
  std::memset(&pi, 0, sizeof(pi));
  pi.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&pi, path.c_str()))
    throw std::runtime_error("read_png: cannot read '" + path + "': " + pi.message);
  pi.format = PNG_FORMAT_RGBA;
  Image img;
  img.width = int(pi.width);
  img.height = int(pi.height);
  img.rgba.resize(PNG_IMAGE_SIZE(pi));
  if (!png_image_finish_read(&pi, nullptr, img.rgba.data(), 0, nullptr)) {
    std::string msg = pi.message;
    png_image_free(&pi);
    throw std::runtime_error("read_png: cannot decode '" + path + "': " + msg);
  }
  return img;
}

ImageDiff compare_images(const Image& a, const Image& b, int tol) {
  ImageDiff d;
  d.same_size = a.width == b.width && a.height == b.height && !a.empty();
  if (!d.same_size) {
    d.mean_abs = 255;
    d.frac_differing = 1;
    return d;
  }
  const size_t n = size_t(a.width) * a.height;
  double sum = 0;
  size_t differing = 0;
  for (size_t i = 0; i < n; ++i) {
    int worst = 0;
    for (int c = 0; c < 3; ++c) {
      const int e = std::abs(int(a.rgba[i * 4 + c]) - int(b.rgba[i * 4 + c]));
      sum += e;
      worst = e > worst ? e : worst;
    }
    differing += worst > tol;
  }
  d.mean_abs = sum / double(n * 3);
  d.frac_differing = double(differing) / double(n);
  return d;
}

}  // namespace rockcut::render
