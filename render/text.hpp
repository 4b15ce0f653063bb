// rockcut: text with FreeType, blended on the CPU into an Image.
// One Font per thread (FreeType handles are not shared between threads).
#pragma once
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "render/image.hpp"

namespace rockcut::render {

enum class Align { kLeft, kCentre, kRight };

class Font {
 public:
  // Loads a TrueType file; throws naming the path if it is missing or unreadable.
  explicit Font(const std::string& path = default_font_path());
  ~Font();
  Font(const Font&) = delete;
  Font& operator=(const Font&) = delete;

  // fonts-dejavu-core's DejaVuSans.ttf.
  static std::string default_font_path();
  // The calling thread's default font, loaded on first use.
  static Font& thread_default();

  // Width of a UTF-8 string at a pixel size [px].
  int text_width(const std::string& s, int px);
  // Draws a UTF-8 string with its baseline at y; x is the left, centre or right end.
  void draw(Image& img, int x, int y, const std::string& s, int px, uint32_t rgb,
            Align align = Align::kLeft);
  // Draws the string rotated 90 degrees counter-clockwise (reading upwards), its
  // baseline at x and its centre at y (axis labels).
  void draw_vertical(Image& img, int x, int y, const std::string& s, int px, uint32_t rgb);

 private:
  struct Glyph {
    int w = 0, h = 0, left = 0, top = 0, advance = 0;
    std::vector<uint8_t> alpha;
  };
  const Glyph& glyph(uint32_t code, int px);

  void* lib_ = nullptr;   // FT_Library
  void* face_ = nullptr;  // FT_Face
  std::map<uint64_t, Glyph> cache_;
};

}  // namespace rockcut::render
