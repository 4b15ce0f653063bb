// rockcut render RESULTS.h5 (--frame K | --penetration MM | --last) --out PNG [options]:
// re-draws a saved frame with other colours, window or size, without re-running.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "io/h5file.hpp"
#include "io/results_h5.hpp"
#include "tools/commands.hpp"
#ifdef ROCKCUT_HAVE_RENDER
#include "render/image.hpp"
#include "render/renderer.hpp"
#endif

namespace rockcut::tools {
namespace {

struct RenderArgs {
  std::string file, out, mode = "plain", window, size = "1600x1000";
  long long frame = -1;
  double penetration_mm = std::nan("");
  bool last = false, no_overlay = false;
};

// Penetration [mm] at time t from the history columns (linear in time); NaN without them.
double penetration_at(const std::vector<double>& t, const std::vector<double>& pen, double time) {
  if (t.empty() || t.size() != pen.size()) return std::nan("");
  if (time <= t.front()) return pen.front();
  for (size_t k = 1; k < t.size(); ++k)
    if (time <= t[k]) {
      const double f = t[k] > t[k - 1] ? (time - t[k - 1]) / (t[k] - t[k - 1]) : 1.0;
      return pen[k - 1] + f * (pen[k] - pen[k - 1]);
    }
  return pen.back();
}

// The frame's penetration [mm] from the history, or its largest crack stamp as a fallback.
struct FramePick {
  size_t k = 0;
  std::vector<double> pen_mm;  // per frame (NaN if unknown)
};

FramePick choose_frame(const ResultsReader& r, const RenderArgs& a) {
  const std::string& f = a.file;
  FramePick p;
  const auto names = r.history_names();
  auto has = [&](const char* n) { return std::find(names.begin(), names.end(), n) != names.end(); };
  std::vector<double> t, pen;
  if (has("time_s") && has("penetration_mm"))
    t = r.history("time_s"), pen = r.history("penetration_mm");
  for (double time : r.times()) p.pen_mm.push_back(penetration_at(t, pen, time));
  if (r.frames() == 0) throw std::runtime_error("results file '" + f + "': holds no frames");
  const int chosen = (a.frame >= 0) + a.last + !std::isnan(a.penetration_mm);
  if (chosen != 1) throw std::runtime_error("give exactly one of --frame, --penetration, --last");
  if (a.last) {
    p.k = r.frames() - 1;
  } else if (a.frame >= 0) {
    if (size_t(a.frame) >= r.frames())
      throw std::runtime_error("results file '" + f + "': --frame " + std::to_string(a.frame) +
                               " requested, the file has frames 0.." +
                               std::to_string(r.frames() - 1));
    p.k = size_t(a.frame);
  } else {
    if (pen.empty())
      throw std::runtime_error("results file '" + f +
                               "': no penetration_mm/time_s history, so --penetration cannot "
                               "pick a frame (use --frame)");
    double best = 1e300;
    for (size_t k = 0; k < p.pen_mm.size(); ++k)
      if (std::fabs(p.pen_mm[k] - a.penetration_mm) < best)
        best = std::fabs(p.pen_mm[k] - a.penetration_mm), p.k = k;
  }
  return p;
}

#ifdef ROCKCUT_HAVE_RENDER
// "x0,y0,x1,y1" in mm -> a world window [m].
render::WorldRect parse_window(const std::string& s) {
  render::WorldRect w;
  double v[4];
  char tail = 0;
  if (std::sscanf(s.c_str(), "%lf,%lf,%lf,%lf%c", &v[0], &v[1], &v[2], &v[3], &tail) != 4)
    throw std::runtime_error("--window '" + s + "': expected x0,y0,x1,y1 in mm");
  w = {v[0] * 1e-3, v[1] * 1e-3, v[2] * 1e-3, v[3] * 1e-3};
  if (!w.valid()) throw std::runtime_error("--window '" + s + "': needs x1 > x0 and y1 > y0");
  return w;
}

void parse_size(const std::string& s, int* w, int* h) {
  char tail = 0;
  if (std::sscanf(s.c_str(), "%dx%d%c", w, h, &tail) != 2 || *w < 16 || *h < 16 || *w > 16384 ||
      *h > 16384)
    throw std::runtime_error("--size '" + s + "': expected WxH, each 16..16384 pixels");
}

// The reader's frame k as the renderer's input: discs present at that frame (removed
// ones are skipped), cracks up to its step, walls, fragment ids, broken bonds,
// displacement from frame 0 and speed.
render::FrameData frame_data(const ResultsReader& r, size_t k, const std::string& caption) {
  const ResultsFrame fr = r.frame(k);
  const ResultsFrame f0 = k == 0 ? fr : r.frame(0);
  const BondState b = r.bonds();
  const size_t n = fr.x.size();
  std::vector<float> broken(n, 0.f);
  for (size_t q = 0; q < b.size(); ++q)
    if (!fr.bond_intact[q] && b.i[q] < n && b.j[q] < n)
      broken[b.i[q]] += 1.f, broken[b.j[q]] += 1.f;
  render::FrameData d;
  for (size_t s = 0; s < n; ++s) {
    if (!std::isfinite(fr.x[s]) || !std::isfinite(fr.y[s])) continue;  // removed disc
    d.x.push_back(float(fr.x[s]));
    d.y.push_back(float(fr.y[s]));
    d.r.push_back(float(fr.r[s]));
    d.fragment.push_back(fr.fragment_id[s] < -1 ? 0 : fr.fragment_id[s]);
    d.broken_bonds.push_back(broken[s]);
    const bool have0 = std::isfinite(f0.x[s]) && std::isfinite(f0.y[s]);
    d.displacement.push_back(have0 ? float(std::hypot(fr.x[s] - f0.x[s], fr.y[s] - f0.y[s])) : 0.f);
    d.speed.push_back(float(std::hypot(fr.vx[s], fr.vy[s])));
  }
  for (const CrackEvent& c : fr.cracks)
    d.cracks.push_back({c.x, c.y, c.angle, c.length, c.type == CrackType::kShear ? 1 : 0});
  for (const Wall& w : fr.walls) {
    render::WallOutline o;
    o.is_arc = w.shape == WallShape::kArc;
    o.ax = w.ax, o.ay = w.ay, o.bx = w.bx, o.by = w.by;
    o.cx = w.cx, o.cy = w.cy, o.rho = w.rho, o.a0 = w.a0, o.a1 = w.a1;
    o.group = w.group;
    d.walls.push_back(o);
  }
  d.wall_group_names = r.wall_group_names();
  d.caption = caption;
  return d;
}

int render_cmd(const RenderArgs& a) {
  h5::silence_hdf5_errors();
  render::RenderOptions ro;
  ro.mode = render::parse_colour_mode(a.mode);
  parse_size(a.size, &ro.width, &ro.height);
  if (!a.window.empty()) ro.window = parse_window(a.window);
  ro.show_overlay = !a.no_overlay;
  const ResultsReader r(a.file);
  const FramePick p = choose_frame(r, a);
  const ResultsFrame head = r.frame(p.k);
  size_t tensile = 0;
  for (const CrackEvent& c : head.cracks) tensile += c.type == CrackType::kTensile;
  std::ostringstream cap;
  cap.precision(3);
  cap << "frame " << p.k << "  step " << head.step;
  if (!std::isnan(p.pen_mm[p.k])) cap << "  penetration " << std::fixed << p.pen_mm[p.k] << " mm";
  cap << "  tensile " << tensile << "  shear " << head.cracks.size() - tensile;
  render::Renderer renderer;
  const render::Image img = renderer.draw(frame_data(r, p.k, cap.str()), ro);
  render::write_png(img, a.out);
  std::printf("%s: frame %zu (step %lld) drawn as %s, %dx%d\n", a.out.c_str(), p.k,
              static_cast<long long>(head.step), render::colour_mode_name(ro.mode), img.width,
              img.height);
  return 0;
}
#else
int render_cmd(const RenderArgs&) {
  throw std::runtime_error("this rockcut was built without render/ (ROCKCUT_RENDER=OFF)");
}
#endif

const RegisterCommand reg("render", [](CLI::App& app) -> std::function<int()> {
  auto a = std::make_shared<RenderArgs>();
  app.description("re-draw a saved frame of a results file as a PNG");
  app.add_option("results", a->file, "results file (results.h5)")->required();
  app.add_option("--out", a->out, "PNG to write")->required();
  app.add_option("--frame", a->frame, "frame index (0-based)")->check(CLI::NonNegativeNumber);
  app.add_option("--penetration", a->penetration_mm, "the frame nearest this penetration [mm]");
  app.add_flag("--last", a->last, "the last frame");
  app.add_option("--mode", a->mode, "plain, fragment, broken_bonds, displacement or speed");
  app.add_option("--window", a->window, "world window x0,y0,x1,y1 [mm] (default: everything)");
  app.add_option("--size", a->size, "image size WxH [px] (default 1600x1000)");
  app.add_flag("--no-overlay", a->no_overlay, "no caption, legend, scale bar or colour bar");
  return [a] { return render_cmd(*a); };
});

}  // namespace
}  // namespace rockcut::tools
