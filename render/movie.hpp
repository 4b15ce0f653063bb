// rockcut: movies. Frames go as raw RGBA down a pipe into ffmpeg (libx264,
// yuv420p), written to "<path>.part" and renamed when ffmpeg succeeds. Without
// ffmpeg the frames are written as PNGs in "<path without extension>_frames/".
#pragma once
#include <string>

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
  // why to stderr). Throws if neither can be started.
  MovieWriter(const std::string& path, int w, int h, const MovieOptions& o = {});
  ~MovieWriter();  // finishes if finish() was not called
  MovieWriter(const MovieWriter&) = delete;
  MovieWriter& operator=(const MovieWriter&) = delete;

  // Appends a frame of the size given at construction. Throws if ffmpeg died.
  void add(const Image& img);
  // Closes the pipe, waits for ffmpeg, renames the file into place.
  MovieStatus finish();
  bool using_ffmpeg() const { return pid_ > 0; }

 private:
  std::string path_, tmp_, log_, folder_;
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
