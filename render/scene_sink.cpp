// rockcut: the pictures of a run, drawn off the stepping thread.
#include "render/scene_sink.hpp"

#include <chrono>

#include "io/atomic_file.hpp"
#include "render/plot.hpp"
#include "render/snapshot.hpp"

namespace rockcut::render {

RenderSink::RenderSink(const SinkOptions& o) : opt_(o) {
  AsyncWriterOptions mo;
  maps_ = std::make_unique<AsyncFrameWriter>(mo);
  if (!o.movie_path.empty()) {
    AsyncWriterOptions vo;
    vo.movie_path = o.movie_path;
    vo.movie.ffmpeg = o.ffmpeg;
    vo.capacity = 8;
    movie_ = std::make_unique<AsyncFrameWriter>(vo);
  }
}

RenderSink::~RenderSink() {
  if (finished_) return;
  maps_->abandon();
  if (movie_) movie_->abandon();
}

void RenderSink::throw_if_failed() const {
  for (const AsyncFrameWriter* w : {maps_.get(), movie_.get()})
    if (w && w->failed()) throw OutputError("a picture of the run failed: " + w->first_error());
}

void RenderSink::flush() {
  maps_->flush();
  if (movie_) movie_->flush();
  throw_if_failed();
}

void RenderSink::frame(const Model& m, const FrameRequest& req) {
  throw_if_failed();
  const auto t0 = std::chrono::steady_clock::now();
  FrameData f = snapshot(m.p, m.bonds, m.cracks, m.walls);
  f.caption = req.caption;
  if (!req.fragment.empty()) f.fragment = req.fragment;
  RenderOptions ro;
  ro.mode = opt_.mode;
  if (req.window[2] > req.window[0])
    ro.window = {req.window[0], req.window[1], req.window[2], req.window[3]};
  if (!req.file.empty()) {
    ro.width = opt_.map_width;
    ro.height = opt_.map_height;
    maps_->submit(req.movie ? f : std::move(f), ro, req.file);
  }
  if (req.movie && movie_) {
    ro.width = opt_.movie_width;
    ro.height = opt_.movie_height;
    movie_->submit(snapshot(m.p, m.bonds, m.cracks, m.walls), ro);
  }
  draw_wait_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void RenderSink::plot(const PlotRequest& req) {
  PlotSpec ps;
  ps.title = req.title;
  ps.xlabel = req.xlabel;
  ps.ylabel = req.ylabel;
  for (const auto& [name, y] : req.series) {
    Series s;
    s.name = name;
    s.x = req.x;
    s.y = y;
    ps.series.push_back(s);
  }
  write_png(plot_lines(ps), req.file);  // throws naming the file
  notes_["plots"].push_back(req.file);
}

nlohmann::json RenderSink::finish() {
  finished_ = true;
  std::vector<std::string> errors;
  const AsyncWriterResult mr = maps_->finish();
  notes_["crack_maps"] = mr.frames;
  errors = mr.errors;
  if (movie_) {
    const AsyncWriterResult vr = movie_->finish();
    notes_["movie"] = {{"frames", vr.frames},
                       {"ok", vr.movie.ok},
                       {"path", vr.movie.output},
                       {"used_ffmpeg", vr.movie.used_ffmpeg},
                       {"message", vr.movie.message}};
    errors.insert(errors.end(), vr.errors.begin(), vr.errors.end());
  }
  notes_["stepping_thread_seconds"] = draw_wait_s_;
  if (!errors.empty())
    throw OutputError(
        "a picture of the run failed: " + errors.front() +
        (errors.size() > 1 ? " (and " + std::to_string(errors.size() - 1) + " more)" : ""));
  return notes_;
}

}  // namespace rockcut::render
