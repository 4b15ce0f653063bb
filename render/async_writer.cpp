// rockcut: one worker, one bounded queue. Errors are collected, not thrown across
// threads: a failed frame must not stop a simulation that is still producing.
#include "render/async_writer.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <exception>

namespace rockcut::render {

constexpr int kRenderNice = 10;

AsyncFrameWriter::AsyncFrameWriter(const AsyncWriterOptions& o) : opt_(o) {
  if (opt_.capacity == 0) opt_.capacity = 1;
  worker_ = std::thread([this] { run(); });
}

AsyncFrameWriter::~AsyncFrameWriter() { finish(); }

void AsyncFrameWriter::submit(FrameData frame, const RenderOptions& o, std::string png_path) {
  std::unique_lock<std::mutex> lock(mu_);
  not_full_.wait(lock, [this] { return queue_.size() < opt_.capacity || stop_; });
  if (stop_) {
    result_.errors.push_back("AsyncFrameWriter: frame submitted after finish() dropped");
    return;
  }
  queue_.push_back({std::move(frame), o, std::move(png_path)});
  not_empty_.notify_one();
}

bool AsyncFrameWriter::try_submit(FrameData& frame, const RenderOptions& o,
                                  const std::string& png_path) {
  std::lock_guard<std::mutex> lock(mu_);
  if (stop_ || queue_.size() >= opt_.capacity) return false;
  queue_.push_back({std::move(frame), o, png_path});
  not_empty_.notify_one();
  return true;
}

void AsyncFrameWriter::flush() {
  std::unique_lock<std::mutex> lock(mu_);
  idle_.wait(lock, [this] { return (queue_.empty() && !busy_) || finished_; });
}

void AsyncFrameWriter::abandon() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (finished_) return;
    abandon_ = true;
    queue_.clear();
  }
  finish();
}

bool AsyncFrameWriter::failed() const {
  std::lock_guard<std::mutex> lock(mu_);
  return !result_.errors.empty();
}

std::string AsyncFrameWriter::first_error() const {
  std::lock_guard<std::mutex> lock(mu_);
  return result_.errors.empty() ? "" : result_.errors.front();
}

size_t AsyncFrameWriter::pending() const {
  std::lock_guard<std::mutex> lock(mu_);
  return queue_.size();
}

AsyncWriterResult AsyncFrameWriter::finish() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (finished_) return result_;
    stop_ = true;
    not_empty_.notify_all();
    not_full_.notify_all();
  }
  worker_.join();
  std::lock_guard<std::mutex> lock(mu_);
  finished_ = true;
  idle_.notify_all();
  return result_;
}

// The worker: the Renderer (and its GL context) is created and used here only.
void AsyncFrameWriter::run() {
  // The pictures yield to the simulation: on a box whose cores all step the engine (2
  // threads on 2 cores), a drawing or encoding thread at equal priority took a core from a
  // stepping thread at every frame, and the other waited at the next barrier (the default
  // cut's loop 27-33 s on 2 threads against 21 s on 1). Linux's nice is per thread, and
  // the ffmpeg this thread starts inherits it; the queue's back-pressure still bounds how
  // far the frames fall behind.
  sched_param idle{};
  if (pthread_setschedparam(pthread_self(), SCHED_IDLE, &idle) != 0)
    (void)setpriority(PRIO_PROCESS, static_cast<id_t>(syscall(SYS_gettid)), kRenderNice);
  Renderer renderer;
  std::unique_ptr<MovieWriter> movie;
  for (;;) {
    Job job;
    {
      std::unique_lock<std::mutex> lock(mu_);
      not_empty_.wait(lock, [this] { return !queue_.empty() || stop_; });
      if (queue_.empty()) break;  // stop_ and drained
      job = std::move(queue_.front());
      queue_.pop_front();
      busy_ = true;
      not_full_.notify_one();
    }
    process(job, renderer, movie);
  }
  bool abandon = false;
  {
    std::lock_guard<std::mutex> lock(mu_);
    abandon = abandon_;
  }
  MovieStatus ms;
  if (movie && abandon) movie->abandon();
  if (movie && !abandon) ms = movie->finish();
  std::lock_guard<std::mutex> lock(mu_);
  if (movie && !abandon) {
    result_.movie = ms;
    if (!ms.ok) result_.errors.push_back(ms.message);
  }
}

void AsyncFrameWriter::process(Job& job, Renderer& r, std::unique_ptr<MovieWriter>& movie) {
  std::string error;
  try {
    const Image img = r.draw(job.frame, job.options);
    if (!job.png.empty()) write_png(img, job.png, opt_.png_level, opt_.png_no_filter);
    if (!opt_.movie_path.empty()) {
      if (!movie)
        movie = std::make_unique<MovieWriter>(opt_.movie_path, img.width, img.height, opt_.movie);
      movie->add(img);
    }
  } catch (const std::exception& e) {
    error = e.what();
  }
  std::lock_guard<std::mutex> lock(mu_);
  ++result_.frames;
  if (!error.empty()) result_.errors.push_back(error);
  busy_ = false;
  idle_.notify_all();
}

}  // namespace rockcut::render
