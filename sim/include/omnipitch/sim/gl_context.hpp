#pragma once
// An off-screen OpenGL 4.5 core context (OSMesa, software rendering with llvmpipe).
// Everything else in sim/ draws into its own framebuffer objects and needs only a
// current context, so an EGL context on a GPU can stand in for this one.

#include <memory>
#include <string>

namespace omnipitch {

class GlContext {
 public:
  /// Creates and makes current a 4.5 core context; throws std::runtime_error with the
  /// reason when OSMesa cannot give one.
  GlContext();
  ~GlContext();
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;

  void makeCurrent();
  /// "4.5 (Core Profile) Mesa 22.3.6" and the renderer, for logs.
  std::string description() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace omnipitch
