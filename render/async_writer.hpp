// rockcut: drawing, PNG encoding and the movie pipe off the stepping thread.
// The stepping thread hands over a snapshot copy (FrameData, moved in) and
// continues; one worker thread owns the Renderer, hence the GL context, which must
// be current on the thread that draws.
#pragma once
#include <condition_variable>
#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "render/frame_view.hpp"
#include "render/movie.hpp"
#include "render/renderer.hpp"

namespace rockcut::render {

struct AsyncWriterOptions {
  size_t capacity = 4;        // queued frames at most; submit() waits when full
  int png_level = 1;          // zlib level of PNGs
  bool png_no_filter = true;  // PNG_FILTER_NONE (see docs/dev/rendering.md)
  std::string movie_path;     // every frame also goes to this movie; "" for none
  MovieOptions movie;
};

struct AsyncWriterResult {
  size_t frames = 0;                // frames processed (failed ones included)
  std::vector<std::string> errors;  // one line per failed frame or output
  MovieStatus movie;                // when a movie was asked for
};

class AsyncFrameWriter {
 public:
  explicit AsyncFrameWriter(const AsyncWriterOptions& o = {});
  ~AsyncFrameWriter();  // finish()
  AsyncFrameWriter(const AsyncFrameWriter&) = delete;
  AsyncFrameWriter& operator=(const AsyncFrameWriter&) = delete;

  // Queues a frame: drawn with o, written to png_path if not "" and appended to
  // the movie if any. Blocks while the queue is full (back-pressure, so memory
  // stays bounded); try_submit returns false instead.
  void submit(FrameData frame, const RenderOptions& o, std::string png_path = "");
  bool try_submit(FrameData& frame, const RenderOptions& o, const std::string& png_path = "");
  // Drains the queue, stops the worker, closes the movie. Idempotent.
  AsyncWriterResult finish();
  // Waits until every frame submitted so far is drawn and written (or has failed).
  void flush();
  // Drops the queued frames, stops the worker and abandons the movie (its temp is
  // removed): the run failed. Idempotent; finish() afterwards returns what was done.
  void abandon();
  // Whether some frame or output has failed so far; first_error() says which.
  bool failed() const;
  std::string first_error() const;
  size_t pending() const;

 private:
  struct Job {
    FrameData frame;
    RenderOptions options;
    std::string png;
  };
  void run();
  void process(Job& job, Renderer& r, std::unique_ptr<MovieWriter>& movie);

  AsyncWriterOptions opt_;
  mutable std::mutex mu_;
  std::condition_variable not_empty_, not_full_, idle_;
  std::deque<Job> queue_;
  bool stop_ = false, finished_ = false, busy_ = false, abandon_ = false;
  AsyncWriterResult result_;
  std::thread worker_;
};

}  // namespace rockcut::render
