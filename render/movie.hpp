// rockcut: movies. Frames go as raw RGBA down a pipe into ffmpeg (libx264,
// yuv420p), written to an atomic temp ("<path>.tmp.<pid>", io/atomic_file) and renamed
// when ffmpeg succeeds. Without ffmpeg the frames are written as PNGs in
// "<path without extension>_frames/".
#pragma once
#include <string>

#include "io/atomic_file.hpp"
#include "render/image.hpp"

namespace rockcut::render {

struct MovieOptions {
  std::string ffmpeg = "ffmpeg";  // executable: a name looked up in PATH, or a path
  int fps = 25;                   // frames per second
  int crf = 20;                   // x264 quality (lower is better)
  int png_level = 1;              // zlib level of fallback PNG frames
};

struct MovieStatus {
  bool ok = false;           // the movie (or the PNG folder) is complete
  bool used_ffmpeg = false;  // false: PNG frames were written instead
  int frames = 0;
  std::string output;   // the movie file, or the PNG folder
  std::string message;  // what happened, for the user
};

class MovieWriter {
 public:
  // Starts ffmpeg for w x h frames [px], or prepares the PNG folder (and prints
  // why to stderr). Throws if neither can be started, or if path exists and is not a
  // regular file.
  MovieWriter(const std::string& path, int w, int h, const MovieOptions& o = {});
  ~MovieWriter();  // abandon() if finish() was not called: no unfinished movie appears
  MovieWriter(const MovieWriter&) = delete;
  MovieWriter& operator=(const MovieWriter&) = delete;

  // Appends a frame of the size given at construction. Throws if ffmpeg died.
  void add(const Image& img);
  // Closes the pipe, waits for ffmpeg, renames the file into place.
  MovieStatus finish();
  // Stops ffmpeg and removes its temp: the run that made the movie failed.
  void abandon();
  bool using_ffmpeg() const { return pid_ > 0; }

 private:
  std::string path_, log_, folder_;
  AtomicFile out_;  // ffmpeg writes out_.temp_path()
  int w_, h_;
  MovieOptions opt_;
  int fd_ = -1, pid_ = -1, frames_ = 0;
  bool done_ = false;
  MovieStatus status_;
};

// Whether an executable can be run: a path with '/' is checked directly, a bare
// name is searched in PATH. Returns the resolved path or "".
std::string find_executable(const std::string& name);

}  // namespace rockcut::render
