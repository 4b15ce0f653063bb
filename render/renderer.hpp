// rockcut: offscreen renderer of crack maps (OSMesa GL, headless).
//
// The render/ module, in the order a caller meets it:
//   frame_view.hpp  FrameData: an owning snapshot of one frame (discs, cracks, walls,
//                   caption). The only input; the renderer never sees core's Model.
//   snapshot.hpp    FrameData snapshot(const ParticleState&, const std::vector<CrackEvent>&,
//                   const WallSet&) and an overload with BondState (broken bonds per disc).
//   renderer.hpp    Renderer::draw(const FrameData&, const RenderOptions&) -> Image:
//                   discs (instanced quads, anti-aliased circles in the fragment shader),
//                   cracks (red tensile, blue shear), walls, the pick filled, plus a
//                   CPU overlay: caption, legend, scale bar [mm], colour bar.
//   image.hpp       Image (RGBA8, rows top to bottom); write_png (atomic, level 1 +
//                   no filter by default), read_png, encode_png, compare_images.
//   panel.hpp       draw_panels(): several frames side by side with one shared scale
//                   and a sub-caption each (Fig. 10, Fig. 11); compose_panel() for images.
//   movie.hpp       MovieWriter: raw RGBA piped into ffmpeg (libx264), temporary name
//                   renamed when complete; PNG frames in a folder if ffmpeg is missing.
//   async_writer.hpp AsyncFrameWriter: a worker thread with a bounded queue that owns
//                   the GL context and does draw + PNG + movie off the stepping thread.
//   plot.hpp        plot_lines(PlotSpec), plot_bars(BarSpec) -> Image (CPU raster).
//
// Threads: a Renderer's GL context is made current on the thread that calls draw();
// use one Renderer from one thread at a time (AsyncFrameWriter owns its own).
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "render/frame_view.hpp"
#include "render/image.hpp"

namespace rockcut::render {

enum class ColourMode {
  kPlain,         // every disc the rock colour
  kFragment,      // fragment id: each id > 0 its own colour, -1 (crushed) grey, 0 plain
  kBrokenBonds,   // number of broken bonds per disc (colour bar)
  kDisplacement,  // displacement magnitude (colour bar, mm)
  kSpeed,         // velocity magnitude (colour bar, m/s)
};
// "plain", "fragment", "broken_bonds", "displacement", "speed"; throws on others.
ColourMode parse_colour_mode(const std::string& name);
const char* colour_mode_name(ColourMode m);

struct RenderOptions;
struct FrameData;
// The per-disc scalar a mode colours by (nullptr for plain and fragment).
const std::vector<float>* mode_scalar(const FrameData& f, ColourMode m);
// The colour-bar range [lo, hi] (SI) of a scalar: the options' range if set, else 0..max.
void colour_range(const std::vector<float>& v, const RenderOptions& o, float* lo, float* hi);

// An axis-aligned world rectangle [m]; invalid (x1 <= x0) means automatic.
struct WorldRect {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  bool valid() const { return x1 > x0 && y1 > y0; }
};

struct RenderOptions {
  int width = 1600, height = 1000;  // image size [px]
  ColourMode mode = ColourMode::kPlain;
  WorldRect window;      // world window [m]; auto: discs and walls + margin
  double margin = 0.04;  // auto-window margin, fraction of its size
  bool show_discs = true, show_cracks = true, show_walls = true;
  bool show_overlay = true;              // caption, legend, scale bar, colour bar
  float crack_width_px = 2.0f;           // crack line width [px]
  float wall_width_px = 2.0f;            // wall line width [px]
  float scalar_min = 0, scalar_max = 0;  // colour bar range (SI); max <= min: 0..data max
  uint32_t background = 0xFFFFFF;        // 0xRRGGBB
  uint32_t rock_colour = 0xE3D6BC;       // light beige
  uint32_t crushed_colour = 0x8F8F8F;
  uint32_t tensile_colour = 0xD01C1C;  // red
  uint32_t shear_colour = 0x1A3FD0;    // blue
  uint32_t wall_colour = 0x202020;
  uint32_t pick_colour = 0x383838;
};

// Where the world lands in the image: pixel = (ox + (wx - cx) s, oy - (wy - cy) s).
struct ViewTransform {
  double cx = 0, cy = 0;  // world point at the scene centre [m]
  double ox = 0, oy = 0;  // its pixel position
  double s = 1;           // pixels per metre
  int scene_x0 = 0, scene_y0 = 0, scene_x1 = 0, scene_y1 = 0;  // scene area [px]
  double px(double wx) const { return ox + (wx - cx) * s; }
  double py(double wy) const { return oy - (wy - cy) * s; }
};

// Bounding box of discs and walls, grown by margin (fraction of its size).
WorldRect auto_window(const FrameData& f, double margin);
// The fit of a window into the image's scene area (equal scale on x and y).
ViewTransform fit_view(const WorldRect& w, const RenderOptions& o);

class Renderer {
 public:
  Renderer();  // the GL context is made on the first draw, on that thread
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Draws a frame: render() + read_back() + overlay. Throws on bad input
  // (per-disc arrays of the wrong length, a colour mode without its data).
  Image draw(const FrameData& f, const RenderOptions& o);

  // The three stages apart, for timing. render() issues the GL draw and waits for
  // it (glFinish); read_back() copies the pixels (glReadPixels) into img.
  ViewTransform render(const FrameData& f, const RenderOptions& o);
  void read_back(Image& img);
  static void draw_overlay(Image& img, const FrameData& f, const RenderOptions& o,
                           const ViewTransform& v);

 private:
  struct Gl;
  std::unique_ptr<Gl> gl_;
};

}  // namespace rockcut::render
