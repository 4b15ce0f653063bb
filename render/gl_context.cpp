// rockcut: OSMesa context creation (core profile 3.3; Mesa 22 reports 4.5).
#include "render/gl_context.hpp"

#include <GL/osmesa.h>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace rockcut::render {

struct GlContext::Impl {
  OSMesaContext ctx = nullptr;
  std::vector<uint32_t> buffer;
};

GlContext::GlContext(int w, int h) : impl_(std::make_unique<Impl>()) {
  const int attrs[] = {OSMESA_FORMAT,
                       OSMESA_RGBA,
                       OSMESA_DEPTH_BITS,
                       0,
                       OSMESA_STENCIL_BITS,
                       8,
                       OSMESA_PROFILE,
                       OSMESA_CORE_PROFILE,
                       OSMESA_CONTEXT_MAJOR_VERSION,
                       3,
                       OSMESA_CONTEXT_MINOR_VERSION,
                       3,
                       0};
  impl_->ctx = OSMesaCreateContextAttribs(attrs, nullptr);
  if (!impl_->ctx) throw std::runtime_error("OSMesa: cannot create a GL 3.3 core-profile context");
  make_current(w, h);
}

GlContext::~GlContext() {
  if (impl_->ctx) OSMesaDestroyContext(impl_->ctx);
}

void GlContext::make_current(int w, int h) {
  if (w <= 0 || h <= 0 || w > 16384 || h > 16384)
    throw std::runtime_error("GlContext: bad image size " + std::to_string(w) + "x" +
                             std::to_string(h));
  if (w != w_ || h != h_) impl_->buffer.assign(size_t(w) * h, 0);
  if (!OSMesaMakeCurrent(impl_->ctx, impl_->buffer.data(), GL_UNSIGNED_BYTE, w, h))
    throw std::runtime_error("OSMesa: OSMesaMakeCurrent failed");
  w_ = w;
  h_ = h;
}

}  // namespace rockcut::render
