// rockcut: the one place a GL context is made. OSMesa (Mesa's software GL,
// llvmpipe) gives a headless core-profile 3.3 context; the drawing code only
// needs "a current 3.3 core context with an RGBA8 + stencil default framebuffer",
// so a hardware (EGL) context can replace this file without touching renderer.cpp.
#pragma once

#include <memory>

namespace rockcut::render {

class GlContext {
 public:
  // Creates a context rendering into an owned w x h RGBA8 buffer with an 8-bit
  // stencil. Throws std::runtime_error if OSMesa cannot make a 3.3 core context.
  GlContext(int w, int h);
  ~GlContext();
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;

  // Makes the context current on the calling thread, resizing its buffer if the
  // size changed. GL contexts are current per thread: call before drawing.
  void make_current(int w, int h);
  int width() const { return w_; }
  int height() const { return h_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int w_ = 0, h_ = 0;
};

}  // namespace rockcut::render
