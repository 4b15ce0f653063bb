// rockcut run SCENE --out DIR [--set key=value]... [--threads N] [--quiet] [--resume]
//             [--max-discs N]
#include <filesystem>
#include <memory>

#include "drivers/scene.hpp"
#include "io/config.hpp"
#include "tools/commands.hpp"
#ifdef ROCKCUT_HAVE_RENDER
#include "render/scene_sink.hpp"
#endif

namespace rockcut::tools {
namespace {

struct RunArgs {
  std::string scene;
  std::vector<std::string> sets;
  RunOptions opt;
};

#ifdef ROCKCUT_HAVE_RENDER
// A resume does not replace the movie of the run before it (a run stopped by a signal
// closed its movie): its frames from the checkpoint on go to crack_movie_partN.mp4.
std::string movie_path(const RunOptions& opt) {
  const std::string first = opt.out_dir + "/crack_movie.mp4";
  if (!opt.resume || !std::filesystem::exists(first)) return first;
  for (int n = 2;; ++n) {
    const std::string p = opt.out_dir + "/crack_movie_part" + std::to_string(n) + ".mp4";
    if (!std::filesystem::exists(p)) return p;
  }
}
#endif

int run(const RunArgs& a) {
  RunOptions opt = a.opt;
  opt.scene_path = a.scene;
  const Config cfg = load_config(a.scene, a.sets);
#ifdef ROCKCUT_HAVE_RENDER
  // Every scene but the box and discs scenes draws something (maps, a movie, plots); the sink
  // draws what the scene asks for, with the scene's image keys where it has them.
  std::unique_ptr<render::RenderSink> sink;
  if (cfg.scene != "box" && cfg.scene != "discs") {
    render::SinkOptions so;
    if (cfg.values.count("output.colour_mode")) {
      so.mode = render::parse_colour_mode(cfg.str("output.colour_mode"));
      so.map_width = static_cast<int>(cfg.integer("output.image_width_px"));
      so.map_height = static_cast<int>(cfg.integer("output.image_height_px"));
      if (cfg.num("output.movie_every_mm") > 0) so.movie_path = movie_path(opt);
    }
    sink = std::make_unique<render::RenderSink>(so);
    opt.sink = sink.get();
  }
#endif
  return run_scene(cfg, opt);
}

const RegisterCommand reg("run", [](CLI::App& app) -> std::function<int()> {
  auto a = std::make_shared<RunArgs>();
  app.description("run a scene file");
  app.add_option("scene", a->scene, "scene file (TOML)")->required();
  app.add_option("--out", a->opt.out_dir, "output folder")->required();
  app.add_option("--set", a->sets, "override a scene key: key=value (repeatable)");
  app.add_option("--threads", a->opt.threads, "OpenMP threads (default: all)")
      ->check(CLI::Range(0, 1024));
  app.add_flag("--quiet", a->opt.quiet, "no progress output");
  app.add_flag("--resume", a->opt.resume, "continue from the output folder's last checkpoint");
  app.add_option("--max-discs", a->opt.max_discs,
                 "refuse a specimen or box estimated above this many discs (default 1000000, "
                 "about 1 GB)")
      ->check(CLI::Range(1.0, 4e9));
  return [a] { return run(*a); };
});

const RegisterCommand help("scene-help", [](CLI::App& app) -> std::function<int()> {
  app.description("print every scene key with its unit, default and range (Markdown)");
  return [] {
    std::fputs(scene_help_markdown().c_str(), stdout);
    return 0;
  };
});

}  // namespace
}  // namespace rockcut::tools
