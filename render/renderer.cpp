// rockcut: the GL part of the renderer. Discs are instanced quads shaded as
// anti-aliased circles (triangle fans cost several times more on llvmpipe: the
// vertex work per disc dominates); cracks and walls are instanced quads shaded as
// round-capped anti-aliased lines; the pick is filled with the stencil
// even-odd trick, so its segments and arc need no ordering.
#define GL_GLEXT_PROTOTYPES
#include "render/renderer.hpp"

#include <GL/glcorearb.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "render/colormap.hpp"
#include "render/gl_context.hpp"

namespace rockcut::render {

namespace {

// Pixel position of a point given relative to the view centre, then NDC. The y
// axis of NDC runs downwards here so that glReadPixels returns rows top first.
const char* kCommonVs = R"(#version 330 core
uniform float u_s; uniform vec2 u_o; uniform vec2 u_size;
vec2 to_px(vec2 w) { return vec2(u_o.x + w.x * u_s, u_o.y - w.y * u_s); }
vec4 to_ndc(vec2 p) { return vec4(p / u_size * 2.0 - 1.0, 0.0, 1.0); }
)";

const char* kDiscVs = R"(
layout(location = 0) in vec3 a_disc;   // centre (relative) [m], radius [m]
layout(location = 1) in vec4 a_colour;
out vec2 v_local; out float v_rpx; out vec4 v_colour;
void main() {
  vec2 corner = vec2((gl_VertexID & 1) * 2 - 1, (gl_VertexID >> 1) * 2 - 1);
  v_rpx = a_disc.z * u_s;
  v_local = corner * (v_rpx + 1.0);
  v_colour = a_colour;
  gl_Position = to_ndc(to_px(a_disc.xy) + v_local);
})";

// Coverage from the distance to the rim; a one-pixel darker rim once discs are
// big enough for it not to dominate.
const char* kDiscFs = R"(#version 330 core
in vec2 v_local; in float v_rpx; in vec4 v_colour; out vec4 o_colour;
void main() {
  float d = length(v_local);
  float a = clamp(v_rpx + 0.5 - d, 0.0, 1.0);
  if (a <= 0.0) discard;
  float rim = v_rpx > 5.0 ? clamp(d - (v_rpx - 1.5), 0.0, 1.0) * 0.35 : 0.0;
  o_colour = vec4(v_colour.rgb * (1.0 - rim), a);
})";

const char* kLineVs = R"(
layout(location = 0) in vec4 a_ends;   // (ax, ay, bx, by) relative [m]
layout(location = 1) in vec4 a_colour;
layout(location = 2) in float a_half;  // half width [px]
out vec2 v_local; out float v_len; out float v_half; out vec4 v_colour;
void main() {
  vec2 a = to_px(a_ends.xy), b = to_px(a_ends.zw);
  float len = length(b - a);
  vec2 t = len > 1e-6 ? (b - a) / len : vec2(1.0, 0.0);
  vec2 n = vec2(-t.y, t.x);
  float ext = a_half + 1.0;
  float along = (gl_VertexID & 1) == 0 ? -ext : len + ext;
  float across = (gl_VertexID >> 1) == 0 ? -ext : ext;
  v_local = vec2(along, across); v_len = len; v_half = a_half; v_colour = a_colour;
  gl_Position = to_ndc(a + t * along + n * across);
})";

const char* kLineFs = R"(#version 330 core
in vec2 v_local; in float v_len; in float v_half; in vec4 v_colour; out vec4 o_colour;
void main() {
  float d = length(vec2(v_local.x - clamp(v_local.x, 0.0, v_len), v_local.y));
  float a = clamp(v_half + 0.5 - d, 0.0, 1.0);
  if (a <= 0.0) discard;
  o_colour = vec4(v_colour.rgb, a);
})";

const char* kFillVs = R"(
layout(location = 0) in vec2 a_pos;   // relative [m]
void main() { gl_Position = to_ndc(to_px(a_pos)); })";

const char* kFillFs = R"(#version 330 core
uniform vec4 u_colour; out vec4 o_colour;
void main() { o_colour = u_colour; })";

GLuint compile(GLenum kind, const std::string& src) {
  GLuint s = glCreateShader(kind);
  const char* p = src.c_str();
  glShaderSource(s, 1, &p, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048];
    glGetShaderInfoLog(s, sizeof log, nullptr, log);
    throw std::runtime_error(std::string("renderer: shader compile failed: ") + log);
  }
  return s;
}

GLuint program(const char* vs, const char* fs) {
  GLuint p = glCreateProgram();
  GLuint v = compile(GL_VERTEX_SHADER, std::string(kCommonVs) + vs);
  GLuint f = compile(GL_FRAGMENT_SHADER, fs);
  glAttachShader(p, v);
  glAttachShader(p, f);
  glLinkProgram(p);
  glDeleteShader(v);
  glDeleteShader(f);
  GLint ok = 0;
  glGetProgramiv(p, GL_LINK_STATUS, &ok);
  if (!ok) throw std::runtime_error("renderer: shader link failed");
  return p;
}

struct DiscInstance {
  float x, y, r;
  uint32_t rgba;
};
struct LineInstance {
  float ax, ay, bx, by;
  uint32_t rgba;
  float half;
};

// 0xRRGGBB -> bytes R, G, B, A in memory order (GL_UNSIGNED_BYTE attribute).
uint32_t pack(uint32_t rgb) {
  return ((rgb >> 16) & 255u) | (((rgb >> 8) & 255u) << 8) | ((rgb & 255u) << 16) | 0xFF000000u;
}

void require_size(const char* what, size_t got, size_t n) {
  if (got != n)
    throw std::runtime_error(std::string("FrameData: ") + what + " has " + std::to_string(got) +
                             " entries, expected " + std::to_string(n) + " (one per disc)");
}

}  // namespace

void colour_range(const std::vector<float>& v, const RenderOptions& o, float* lo, float* hi) {
  *lo = o.scalar_min;
  *hi = o.scalar_max;
  if (o.scalar_max > o.scalar_min) return;
  float m = 0;
  for (float s : v) m = std::max(m, std::isfinite(s) ? s : 0.f);
  *lo = 0;
  *hi = m > 0 ? m : 1.f;
}

const std::vector<float>* mode_scalar(const FrameData& f, ColourMode m) {
  switch (m) {
    case ColourMode::kBrokenBonds:
      return &f.broken_bonds;
    case ColourMode::kDisplacement:
      return &f.displacement;
    case ColourMode::kSpeed:
      return &f.speed;
    default:
      return nullptr;
  }
}

ColourMode parse_colour_mode(const std::string& name) {
  for (ColourMode m : {ColourMode::kPlain, ColourMode::kFragment, ColourMode::kBrokenBonds,
                       ColourMode::kDisplacement, ColourMode::kSpeed})
    if (name == colour_mode_name(m)) return m;
  throw std::runtime_error("unknown colour mode '" + name +
                           "' (plain, fragment, broken_bonds, displacement, speed)");
}

const char* colour_mode_name(ColourMode m) {
  switch (m) {
    case ColourMode::kFragment:
      return "fragment";
    case ColourMode::kBrokenBonds:
      return "broken_bonds";
    case ColourMode::kDisplacement:
      return "displacement";
    case ColourMode::kSpeed:
      return "speed";
    default:
      return "plain";
  }
}

// GL objects, made once per Renderer on the drawing thread.
struct Renderer::Gl {
  std::unique_ptr<GlContext> ctx;
  GLuint disc_prog = 0, line_prog = 0, fill_prog = 0;
  GLuint vao = 0, disc_vbo = 0, line_vbo = 0, fill_vbo = 0;
  std::vector<DiscInstance> discs;
  std::vector<LineInstance> lines;
  std::vector<float> fill;  // triangles (x, y) of the pick's even-odd fill
  float fill_box[4] = {0, 0, 0, 0};

  void init(int w, int h) {
    ctx = std::make_unique<GlContext>(w, h);
    disc_prog = program(kDiscVs, kDiscFs);
    line_prog = program(kLineVs, kLineFs);
    fill_prog = program(kFillVs, kFillFs);
    glGenVertexArrays(1, &vao);
    glGenBuffers(1, &disc_vbo);
    glGenBuffers(1, &line_vbo);
    glGenBuffers(1, &fill_vbo);
  }
  void fill_pick(const ViewTransform& v, int w, int h, uint32_t rgb);
  void uniforms(GLuint prog, const ViewTransform& v, int w, int h) {
    glUseProgram(prog);
    glUniform1f(glGetUniformLocation(prog, "u_s"), float(v.s));
    glUniform2f(glGetUniformLocation(prog, "u_o"), float(v.ox), float(v.oy));
    glUniform2f(glGetUniformLocation(prog, "u_size"), float(w), float(h));
  }
};

Renderer::Renderer() = default;
Renderer::~Renderer() = default;

namespace {

// Per-disc colours for the chosen mode.
void disc_instances(const FrameData& f, const RenderOptions& o, const ViewTransform& v,
                    std::vector<DiscInstance>& out) {
  const size_t n = f.size();
  require_size("y", f.y.size(), n);
  require_size("r", f.r.size(), n);
  const std::vector<float>* scalar = mode_scalar(f, o.mode);
  if (o.mode == ColourMode::kFragment) require_size("fragment", f.fragment.size(), n);
  if (scalar) require_size(colour_mode_name(o.mode), scalar->size(), n);
  float lo = 0, hi = 1;
  if (scalar) colour_range(*scalar, o, &lo, &hi);
  const float inv = 1.f / std::max(hi - lo, 1e-30f);
  out.resize(n);
  const uint32_t rock = pack(o.rock_colour), crushed = pack(o.crushed_colour);
  for (size_t i = 0; i < n; ++i) {
    uint32_t c = rock;
    if (scalar)
      c = pack(viridis(((*scalar)[i] - lo) * inv));
    else if (o.mode == ColourMode::kFragment)
      c = f.fragment[i] < 0    ? crushed
          : f.fragment[i] == 0 ? rock
                               : pack(fragment_colour(f.fragment[i]));
    out[i] = {float(f.x[i] - v.cx), float(f.y[i] - v.cy), f.r[i], c};
  }
}

void add_line(std::vector<LineInstance>& out, const ViewTransform& v, double ax, double ay,
              double bx, double by, uint32_t rgba, float half) {
  out.push_back(
      {float(ax - v.cx), float(ay - v.cy), float(bx - v.cx), float(by - v.cy), rgba, half});
}

// An arc as a polyline of about 3 px chords.
template <class Fn>
void arc_points(const WallOutline& w, double s, Fn&& fn) {
  double a1 = w.a1;
  while (a1 < w.a0) a1 += 2 * M_PI;
  const int n = std::clamp(int(std::ceil((a1 - w.a0) * w.rho * s / 3.0)), 4, 512);
  for (int k = 0; k <= n; ++k) {
    const double a = w.a0 + (a1 - w.a0) * k / n;
    fn(w.cx + w.rho * std::cos(a), w.cy + w.rho * std::sin(a));
  }
}

}  // namespace

ViewTransform Renderer::render(const FrameData& f, const RenderOptions& o) {
  if (!gl_) {
    gl_ = std::make_unique<Gl>();
    gl_->init(o.width, o.height);
  }
  Gl& g = *gl_;
  g.ctx->make_current(o.width, o.height);
  const WorldRect win = o.window.valid() ? o.window : auto_window(f, o.margin);
  const ViewTransform v = fit_view(win, o);

  glViewport(0, 0, o.width, o.height);
  glDisable(GL_DEPTH_TEST);
  glClearColor(((o.background >> 16) & 255) / 255.f, ((o.background >> 8) & 255) / 255.f,
               (o.background & 255) / 255.f, 1.f);
  glClearStencil(0);
  glClear(GL_COLOR_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
  glEnable(GL_BLEND);
  glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ZERO, GL_ONE);
  glBindVertexArray(g.vao);
  // Keep the scene inside its area (the overlay bands stay background).
  glEnable(GL_SCISSOR_TEST);
  glScissor(v.scene_x0, v.scene_y0, v.scene_x1 - v.scene_x0, v.scene_y1 - v.scene_y0);

  if (o.show_discs && f.size() > 0) {
    disc_instances(f, o, v, g.discs);
    g.uniforms(g.disc_prog, v, o.width, o.height);
    glBindBuffer(GL_ARRAY_BUFFER, g.disc_vbo);
    glBufferData(GL_ARRAY_BUFFER, g.discs.size() * sizeof(DiscInstance), g.discs.data(),
                 GL_STREAM_DRAW);
    glEnableVertexAttribArray(0);
    glEnableVertexAttribArray(1);
    glDisableVertexAttribArray(2);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(DiscInstance), nullptr);
    glVertexAttribPointer(1, 4, GL_UNSIGNED_BYTE, GL_TRUE, sizeof(DiscInstance),
                          reinterpret_cast<void*>(12));
    glVertexAttribDivisor(0, 1);
    glVertexAttribDivisor(1, 1);
    glDrawArraysInstanced(GL_TRIANGLE_STRIP, 0, 4, GLsizei(g.discs.size()));
  }

  // Lines: walls (pick outline too, over its fill) then cracks on top.
  g.lines.clear();
  g.fill.clear();
  int pick = -1;
  for (size_t k = 0; k < f.wall_group_names.size(); ++k)
    if (f.wall_group_names[k] == "pick") pick = int(k);
  if (o.show_walls) {
    for (const WallOutline& w : f.walls) {
      const bool is_pick = w.group == pick;
      const uint32_t c = pack(is_pick ? o.pick_colour : o.wall_colour);
      const float half = 0.5f * o.wall_width_px;
      if (!w.is_arc) {
        add_line(g.lines, v, w.ax, w.ay, w.bx, w.by, c, half);
        if (is_pick)
          g.fill.insert(g.fill.end(), {float(w.ax - v.cx), float(w.ay - v.cy), float(w.bx - v.cx),
                                       float(w.by - v.cy)});
        continue;
      }
      double px = 0, py = 0;
      bool first = true;
      arc_points(w, v.s, [&](double x, double y) {
        if (!first) {
          add_line(g.lines, v, px, py, x, y, c, half);
          if (is_pick)
            g.fill.insert(g.fill.end(),
                          {float(px - v.cx), float(py - v.cy), float(x - v.cx), float(y - v.cy)});
        }
        px = x, py = y, first = false;
      });
    }
    g.fill_pick(v, o.width, o.height, o.pick_colour);
  }
  if (o.show_cracks) {
    const float half = 0.5f * o.crack_width_px;
    const uint32_t ct = pack(o.tensile_colour), cs = pack(o.shear_colour);
    for (const CrackMark& c : f.cracks) {
      const double dx = 0.5 * c.length * std::cos(c.angle), dy = 0.5 * c.length * std::sin(c.angle);
      add_line(g.lines, v, c.x - dx, c.y - dy, c.x + dx, c.y + dy, c.type == 0 ? ct : cs, half);
    }
  }
  if (!g.lines.empty()) {
    g.uniforms(g.line_prog, v, o.width, o.height);
    glBindBuffer(GL_ARRAY_BUFFER, g.line_vbo);
    glBufferData(GL_ARRAY_BUFFER, g.lines.size() * sizeof(LineInstance), g.lines.data(),
                 GL_STREAM_DRAW);
    for (GLuint a = 0; a < 3; ++a) {
      glEnableVertexAttribArray(a);
      glVertexAttribDivisor(a, 1);
    }
    glVertexAttribPointer(0, 4, GL_FLOAT, GL_FALSE, sizeof(LineInstance), nullptr);
    glVertexAttribPointer(1, 4, GL_UNSIGNED_BYTE, GL_TRUE, sizeof(LineInstance),
                          reinterpret_cast<void*>(16));
    glVertexAttribPointer(2, 1, GL_FLOAT, GL_FALSE, sizeof(LineInstance),
                          reinterpret_cast<void*>(20));
    glDrawArraysInstanced(GL_TRIANGLE_STRIP, 0, 4, GLsizei(g.lines.size()));
  }
  glDisable(GL_SCISSOR_TEST);
  glFinish();
  return v;
}

namespace {

// Pairs the loose ends of an open outline (a pick drawn without its shank's top)
// so that the even-odd fill sees closed loops.
void close_outline(std::vector<float>& e) {
  std::vector<std::pair<float, float>> ends;
  const float tol2 = 1e-14f;
  for (size_t k = 0; k < e.size(); k += 2) {
    const float x = e[k], y = e[k + 1];
    auto it = std::find_if(ends.begin(), ends.end(), [&](auto& p) {
      return (p.first - x) * (p.first - x) + (p.second - y) * (p.second - y) < tol2;
    });
    if (it != ends.end())
      ends.erase(it);
    else
      ends.push_back({x, y});
  }
  for (size_t k = 0; k + 1 < ends.size(); k += 2)
    e.insert(e.end(), {ends[k].first, ends[k].second, ends[k + 1].first, ends[k + 1].second});
}

}  // namespace

// Even-odd fill: one triangle (P0, a, b) per edge inverts the stencil; pixels
// inside the outline are covered an odd number of times whatever the edge order.
void Renderer::Gl::fill_pick(const ViewTransform& v, int w, int h, uint32_t rgb) {
  if (fill.empty()) return;
  close_outline(fill);
  std::vector<float> tri;
  tri.reserve(fill.size() / 4 * 6 + 12);
  float x0 = fill[0], y0 = fill[1], x1 = x0, y1 = y0;
  for (size_t k = 0; k < fill.size(); k += 4) {
    tri.insert(tri.end(), {fill[0], fill[1], fill[k], fill[k + 1], fill[k + 2], fill[k + 3]});
    x0 = std::min({x0, fill[k], fill[k + 2]}), x1 = std::max({x1, fill[k], fill[k + 2]});
    y0 = std::min({y0, fill[k + 1], fill[k + 3]}), y1 = std::max({y1, fill[k + 1], fill[k + 3]});
  }
  const size_t n_edges = tri.size() / 2;
  tri.insert(tri.end(), {x0, y0, x1, y0, x1, y1, x0, y0, x1, y1, x0, y1});
  uniforms(fill_prog, v, w, h);
  glUniform4f(glGetUniformLocation(fill_prog, "u_colour"), ((rgb >> 16) & 255) / 255.f,
              ((rgb >> 8) & 255) / 255.f, (rgb & 255) / 255.f, 1.f);
  glBindBuffer(GL_ARRAY_BUFFER, fill_vbo);
  glBufferData(GL_ARRAY_BUFFER, tri.size() * sizeof(float), tri.data(), GL_STREAM_DRAW);
  glEnableVertexAttribArray(0);
  glDisableVertexAttribArray(1);
  glDisableVertexAttribArray(2);
  glVertexAttribDivisor(0, 0);
  glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 0, nullptr);
  glEnable(GL_STENCIL_TEST);
  glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
  glStencilFunc(GL_ALWAYS, 0, 0xFF);
  glStencilOp(GL_KEEP, GL_KEEP, GL_INVERT);
  glDrawArrays(GL_TRIANGLES, 0, GLsizei(n_edges));
  glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  glStencilFunc(GL_NOTEQUAL, 0, 0xFF);
  glStencilOp(GL_ZERO, GL_ZERO, GL_ZERO);
  glDrawArrays(GL_TRIANGLES, GLsizei(n_edges), 6);
  glDisable(GL_STENCIL_TEST);
}

void Renderer::read_back(Image& img) {
  if (!gl_) throw std::runtime_error("Renderer::read_back before render");
  const int w = gl_->ctx->width(), h = gl_->ctx->height();
  if (img.width != w || img.height != h || img.rgba.size() != size_t(w) * h * 4) {
    img.width = w;
    img.height = h;
    img.rgba.resize(size_t(w) * h * 4);
  }
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, img.rgba.data());
}

Image Renderer::draw(const FrameData& f, const RenderOptions& o) {
  const ViewTransform v = render(f, o);
  Image img;
  read_back(img);
  if (o.show_overlay) draw_overlay(img, f, o, v);
  return img;
}

WorldRect auto_window(const FrameData& f, double margin) {
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  auto grow = [&](double x, double y, double r) {
    x0 = std::min(x0, x - r), x1 = std::max(x1, x + r);
    y0 = std::min(y0, y - r), y1 = std::max(y1, y + r);
  };
  for (size_t i = 0; i < f.x.size() && i < f.y.size() && i < f.r.size(); ++i)
    grow(f.x[i], f.y[i], f.r[i]);
  for (const WallOutline& w : f.walls) {
    if (!w.is_arc) {
      grow(w.ax, w.ay, 0);
      grow(w.bx, w.by, 0);
    } else {
      arc_points(w, 1.0 / std::max(w.rho, 1e-9), [&](double x, double y) { grow(x, y, 0); });
    }
  }
  if (!(x1 > x0)) return {-0.05, -0.05, 0.05, 0.05};  // empty frame: 10 cm square
  const double m = margin * std::max(x1 - x0, y1 - y0);
  return {x0 - m, y0 - m, x1 + m, y1 + m};
}

// Bands: footer for caption and legend, right band for the colour bar.
ViewTransform fit_view(const WorldRect& w, const RenderOptions& o) {
  ViewTransform v;
  const bool bar =
      o.show_overlay && o.mode != ColourMode::kPlain && o.mode != ColourMode::kFragment;
  const int fs = std::clamp(o.height / 42, 11, 26);  // overlay font size, as in overlay.cpp
  const int footer = o.show_overlay ? 3 * fs + 8 : 0;
  const int right = bar ? std::max(90, o.width / 12) : 0;
  v.scene_x0 = 0;
  v.scene_y0 = 0;
  v.scene_x1 = std::max(o.width - right, 1);
  v.scene_y1 = std::max(o.height - footer, 1);
  const double sw = v.scene_x1 - v.scene_x0, sh = v.scene_y1 - v.scene_y0;
  v.s = std::min(sw / (w.x1 - w.x0), sh / (w.y1 - w.y0));
  v.cx = 0.5 * (w.x0 + w.x1);
  v.cy = 0.5 * (w.y0 + w.y1);
  v.ox = v.scene_x0 + 0.5 * sw;
  v.oy = v.scene_y0 + 0.5 * sh;
  return v;
}

}  // namespace rockcut::render
