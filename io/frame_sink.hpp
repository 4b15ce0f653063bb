// rockcut: what a run asks to be drawn. Pictures are render/'s business: a scene hands
// what it wants drawn to an observer that tools/ supplies (render/scene_sink.* implements it).
#pragma once
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "engine/model.hpp"

namespace rockcut {

struct FrameRequest {
  std::string file;    // output path of the image ("" for a movie frame only)
  bool movie = false;  // also (or only) a movie frame
  std::string caption;
  std::vector<int32_t> fragment;    // per disc, for the fragment colour mode; may be empty
  double window[4] = {0, 0, 0, 0};  // world window x0, y0, x1, y1 [m]; all 0 = whole scene
};
struct PlotRequest {
  std::string file, title, xlabel, ylabel;
  std::vector<double> x;
  std::vector<std::pair<std::string, std::vector<double>>> series;
};
class FrameSink {
 public:
  virtual ~FrameSink() = default;
  // Takes a snapshot of the model at once (the caller continues stepping). Throws if an
  // earlier picture failed (a full disk), so that the run stops at the next frame.
  virtual void frame(const Model& m, const FrameRequest& req) = 0;
  virtual void plot(const PlotRequest& req) = 0;
  // Waits until every picture asked for so far is written; throws (naming the file) if
  // one failed. A run calls it before each checkpoint, so that a checkpoint means every
  // picture before it is on disk, and --resume redraws only what came after.
  virtual void flush() {}
  // Waits for pending work; returns a note for the summary (e.g. the movie's status).
  // Throws, naming the file, if a picture could not be written. A sink destroyed
  // without finish() (the run failed) abandons what is unfinished (the movie).
  virtual nlohmann::json finish() = 0;
};

}  // namespace rockcut
