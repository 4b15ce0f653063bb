// rockcut: command-line entry point. Each subcommand is a thin wrapper over core/.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <memory>
#include <string>
#include <vector>

#include "core/config.hpp"
#include "core/engine.hpp"
#include "core/scene.hpp"
#ifdef ROCKCUT_HAVE_RENDER
#include "render/scene_sink.hpp"
#endif

namespace {

int cmd_run(const std::string& scene, const std::vector<std::string>& sets,
            rockcut::RunOptions opt) {
  opt.scene_path = scene;
  const rockcut::Config cfg = rockcut::load_config(scene, sets);
#ifdef ROCKCUT_HAVE_RENDER
  // Scenes that draw declare output.colour_mode; the sink draws what they ask for.
  std::unique_ptr<rockcut::render::RenderSink> sink;
  if (cfg.values.count("output.colour_mode")) {
    rockcut::render::SinkOptions so;
    so.mode = rockcut::render::parse_colour_mode(cfg.str("output.colour_mode"));
    so.map_width = static_cast<int>(cfg.integer("output.image_width_px"));
    so.map_height = static_cast<int>(cfg.integer("output.image_height_px"));
    if (cfg.num("output.movie_every_mm") > 0) so.movie_path = opt.out_dir + "/crack_movie.mp4";
    sink = std::make_unique<rockcut::render::RenderSink>(so);
    opt.sink = sink.get();
  }
#endif
  return rockcut::run_scene(cfg, opt);
}

}  // namespace

int main(int argc, char** argv) {
  rockcut::register_builtin_scenes();
  CLI::App app{"rockcut: 2D bonded-particle DEM of rock cutting by a roadheader pick"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string(ROCKCUT_VERSION) + " (" + ROCKCUT_GIT_HASH + ")");

  std::string scene;
  std::vector<std::string> sets;
  rockcut::RunOptions opt;
  auto* run = app.add_subcommand("run", "run a scene file");
  run->add_option("scene", scene, "scene file (TOML)")->required();
  run->add_option("--out", opt.out_dir, "output folder")->required();
  run->add_option("--set", sets, "override a scene key: key=value (repeatable)");
  run->add_option("--threads", opt.threads, "OpenMP threads (default: all)")->check(CLI::Range(0, 1024));
  run->add_flag("--quiet", opt.quiet, "no progress output");
  run->add_flag("--resume", opt.resume, "continue from the output folder's last checkpoint");

  auto* help = app.add_subcommand("scene-help", "print every scene key with unit, default and range");

  CLI11_PARSE(app, argc, argv);
  try {
    if (*run) return cmd_run(scene, sets, opt);
    if (*help) {
      std::fputs(rockcut::scene_help_markdown().c_str(), stdout);
      return 0;
    }
  } catch (const rockcut::ConfigError& e) {
    std::fprintf(stderr, "rockcut: error: %s\n", e.what());
    return 2;
  } catch (const rockcut::Unstable& e) {
    std::fprintf(stderr, "rockcut: the run went unstable and was stopped: %s\n", e.what());
    return 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rockcut: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
