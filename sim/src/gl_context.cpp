#include "omnipitch/sim/gl_context.hpp"

#include <GL/osmesa.h>

#include <stdexcept>
#include <vector>

#include "gl.hpp"

namespace omnipitch {

struct GlContext::Impl {
  OSMesaContext ctx = nullptr;
  // OSMesa wants a default buffer even though all drawing goes to FBOs.
  std::vector<unsigned char> buffer = std::vector<unsigned char>(4 * 4 * 4);
};

GlContext::GlContext() : impl_(std::make_unique<Impl>()) {
  const int attribs[] = {OSMESA_FORMAT,
                         OSMESA_RGBA,
                         OSMESA_DEPTH_BITS,
                         24,
                         OSMESA_PROFILE,
                         OSMESA_CORE_PROFILE,
                         OSMESA_CONTEXT_MAJOR_VERSION,
                         4,
                         OSMESA_CONTEXT_MINOR_VERSION,
                         5,
                         0};
  impl_->ctx = OSMesaCreateContextAttribs(attribs, nullptr);
  if (impl_->ctx == nullptr) {
    throw std::runtime_error(
        "OSMesa could not create an OpenGL 4.5 core context (is libosmesa6 from Mesa >= 20 "
        "installed?)");
  }
  makeCurrent();
}

GlContext::~GlContext() {
  if (impl_->ctx != nullptr) OSMesaDestroyContext(impl_->ctx);
}

void GlContext::makeCurrent() {
  if (!OSMesaMakeCurrent(impl_->ctx, impl_->buffer.data(), GL_UNSIGNED_BYTE, 4, 4)) {
    throw std::runtime_error("OSMesaMakeCurrent failed");
  }
}

std::string GlContext::description() const {
  const auto* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  const auto* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  return std::string(version ? version : "?") + " on " + (renderer ? renderer : "?");
}

}  // namespace omnipitch
