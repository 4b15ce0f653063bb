// rockcut: FreeType text. Glyphs are rendered once per (code point, size) and
// alpha-blended on the CPU: overlay text is a few hundred glyphs a frame, so a GL
// glyph atlas would save nothing measurable and would tie text to a GL context.
#include "render/text.hpp"

#include <ft2build.h>
#include FT_FREETYPE_H

#include <sys/stat.h>

#include <stdexcept>

namespace rockcut::render {

namespace {

// Next code point of a UTF-8 string; malformed bytes come out as '?'.
uint32_t next_utf8(const std::string& s, size_t& i) {
  const unsigned char c = s[i++];
  if (c < 0x80) return c;
  int extra = (c >= 0xF0) ? 3 : (c >= 0xE0) ? 2 : (c >= 0xC0) ? 1 : -1;
  if (extra < 0) return '?';
  uint32_t cp = c & (0x3F >> extra);
  for (int k = 0; k < extra; ++k) {
    if (i >= s.size() || (s[i] & 0xC0) != 0x80) return '?';
    cp = (cp << 6) | (s[i++] & 0x3F);
  }
  return cp;
}

void blend(uint8_t* p, uint32_t rgb, unsigned a) {
  const unsigned c[3] = {(rgb >> 16) & 255u, (rgb >> 8) & 255u, rgb & 255u};
  for (int k = 0; k < 3; ++k) p[k] = uint8_t((c[k] * a + p[k] * (255 - a) + 127) / 255);
}

}  // namespace

std::string Font::default_font_path() { return "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf"; }

Font& Font::thread_default() {
  thread_local Font font;
  return font;
}

Font::Font(const std::string& path) {
  struct stat st;
  if (stat(path.c_str(), &st) != 0)
    throw std::runtime_error("font file '" + path +
                             "' not found (install the Debian package fonts-dejavu-core)");
  FT_Library lib;
  if (FT_Init_FreeType(&lib)) throw std::runtime_error("FreeType initialisation failed");
  FT_Face face;
  if (FT_New_Face(lib, path.c_str(), 0, &face)) {
    FT_Done_FreeType(lib);
    throw std::runtime_error("FreeType cannot load font '" + path + "'");
  }
  lib_ = lib;
  face_ = face;
}

Font::~Font() {
  FT_Done_Face(static_cast<FT_Face>(face_));
  FT_Done_FreeType(static_cast<FT_Library>(lib_));
}

const Font::Glyph& Font::glyph(uint32_t code, int px) {
  const uint64_t key = (uint64_t(px) << 32) | code;
  auto it = cache_.find(key);
  if (it != cache_.end()) return it->second;
  FT_Face face = static_cast<FT_Face>(face_);
  Glyph g;
  FT_Set_Pixel_Sizes(face, 0, FT_UInt(px));
  FT_UInt index = FT_Get_Char_Index(face, code);
  if (index == 0) index = FT_Get_Char_Index(face, '?');
  if (FT_Load_Glyph(face, index, FT_LOAD_RENDER) == 0) {
    const FT_Bitmap& bm = face->glyph->bitmap;
    g.w = int(bm.width);
    g.h = int(bm.rows);
    g.left = face->glyph->bitmap_left;
    g.top = face->glyph->bitmap_top;
    g.advance = int(face->glyph->advance.x >> 6);
    g.alpha.resize(size_t(g.w) * g.h);
    for (int r = 0; r < g.h; ++r)
      for (int c = 0; c < g.w; ++c) g.alpha[size_t(r) * g.w + c] = bm.buffer[r * bm.pitch + c];
  }
  return cache_.emplace(key, std::move(g)).first->second;
}

int Font::text_width(const std::string& s, int px) {
  int w = 0;
  for (size_t i = 0; i < s.size();) w += glyph(next_utf8(s, i), px).advance;
  return w;
}

void Font::draw(Image& img, int x, int y, const std::string& s, int px, uint32_t rgb, Align align) {
  if (align != Align::kLeft) x -= text_width(s, px) / (align == Align::kCentre ? 2 : 1);
  for (size_t i = 0; i < s.size();) {
    const Glyph& g = glyph(next_utf8(s, i), px);
    for (int r = 0; r < g.h; ++r) {
      const int yy = y - g.top + r;
      if (yy < 0 || yy >= img.height) continue;
      for (int c = 0; c < g.w; ++c) {
        const int xx = x + g.left + c;
        const unsigned a = g.alpha[size_t(r) * g.w + c];
        if (a && xx >= 0 && xx < img.width) blend(img.px(xx, yy), rgb, a);
      }
    }
    x += g.advance;
  }
}

void Font::draw_vertical(Image& img, int x, int y, const std::string& s, int px, uint32_t rgb) {
  // Render horizontally into a white scratch image, then copy it rotated,
  // using darkness as coverage.
  const int w = text_width(s, px) + 2, h = px * 3 / 2;
  Image tmp(w, h, 0xFFFFFF);
  const int base = px + 1;
  draw(tmp, 1, base, s, px, 0x000000);
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c) {
      const unsigned a = 255 - tmp.px(c, r)[0];
      // (c, r) -> rotated CCW: column from baseline, row upwards from centre.
      const int xx = x - base + r, yy = y + w / 2 - c;
      if (a && xx >= 0 && xx < img.width && yy >= 0 && yy < img.height)
        blend(img.px(xx, yy), rgb, a);
    }
}

}  // namespace rockcut::render
