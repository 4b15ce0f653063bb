// rockcut: the pictures of a run: crack maps, the movie and plots, drawn off the
// stepping thread from snapshots (core hands them over through FrameSink).
#pragma once
#include <memory>
#include <string>

#include "io/frame_sink.hpp"
#include "render/async_writer.hpp"
#include "render/renderer.hpp"

namespace rockcut::render {

struct SinkOptions {
  int map_width = 1600, map_height = 1000;     // crack maps [px]
  int movie_width = 1280, movie_height = 800;  // movie frames [px]
  ColourMode mode = ColourMode::kPlain;
  std::string movie_path;  // "" for no movie
  std::string ffmpeg = "ffmpeg";
};

class RenderSink : public FrameSink {
 public:
  explicit RenderSink(const SinkOptions& o);
  ~RenderSink() override;  // without finish(): the movie is abandoned
  RenderSink(const RenderSink&) = delete;
  RenderSink& operator=(const RenderSink&) = delete;
  void frame(const Model& m, const FrameRequest& req) override;
  void plot(const PlotRequest& req) override;
  void flush() override;
  nlohmann::json finish() override;

 private:
  void throw_if_failed() const;
  SinkOptions opt_;
  bool finished_ = false;
  std::unique_ptr<AsyncFrameWriter> maps_, movie_;
  nlohmann::json notes_ = nlohmann::json::object();
  double draw_wait_s_ = 0;
};

}  // namespace rockcut::render
