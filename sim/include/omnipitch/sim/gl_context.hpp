#pragma once
// An off-screen OpenGL 4.5 core context from one of two backends, chosen at run time:
//  - OSMesa (libOSMesa.so.8): software rendering with llvmpipe; gone from Mesa 25.1 on.
//  - EGL (libEGL.so.1) without a window: a GPU through the device platform when one is
//    there, else Mesa's surfaceless platform (llvmpipe again, the same bytes as OSMesa).
// Neither library is linked: each is opened when a context asks for it, and the GL
// functions are loaded from the context's own backend. Everything else in sim/ draws into
// its own framebuffer objects and needs only a current context.

#include <memory>
#include <optional>
#include <string>

namespace omnipitch {

enum class GlBackend { kOsmesa, kEgl };

/// "osmesa" or "egl".
const char* glBackendName(GlBackend backend);

/// "osmesa" or "egl"; std::nullopt for "auto". Anything else throws InputError
/// naming `what` (the option or variable it came from, unless empty) and the choices.
std::optional<GlBackend> parseGlBackend(const std::string& text, const std::string& what);

/// The backend a context takes when it is given none: the one the environment variable
/// OMNIPITCH_GL names ("osmesa", "egl"); nullopt when it is unset or "auto".
std::optional<GlBackend> glBackendFromEnvironment();

class GlContext {
 public:
  /// Creates and makes current a 4.5 core context of `backend`. Without one, of the
  /// backend OMNIPITCH_GL names; else OSMesa when its library loads and gives a context,
  /// else EGL. Throws InputError with the reason of every backend it tried.
  explicit GlContext(std::optional<GlBackend> backend = std::nullopt);
  ~GlContext();
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;

  /// Makes this context, and its GL functions, current on the calling thread.
  void makeCurrent();
  GlBackend backend() const;
  /// "4.5 (Core Profile) Mesa 22.3.6 on llvmpipe (LLVM 15.0.6, 256 bits), egl surfaceless",
  /// for logs.
  std::string description() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace omnipitch
