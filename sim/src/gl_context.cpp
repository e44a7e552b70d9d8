#include "omnipitch/sim/gl_context.hpp"

// gl.hpp first: GL/osmesa.h brings GL/gl.h, whose prototypes the project does not use
// and whose version macros would hide glcorearb's typedefs of the GL 1.1 functions.
#include "gl.hpp"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GL/osmesa.h>
#include <dlfcn.h>
#include <fmt/format.h>

#include <cstdlib>
#include <cstring>
#include <vector>

#include "omnipitch/common/error.hpp"

namespace omnipitch {

const char* glBackendName(GlBackend backend) {
  return backend == GlBackend::kOsmesa ? "osmesa" : "egl";
}

std::optional<GlBackend> parseGlBackend(const std::string& text, const std::string& what) {
  if (text == "osmesa") return GlBackend::kOsmesa;
  if (text == "egl") return GlBackend::kEgl;
  if (text == "auto") return std::nullopt;
  const std::string message =
      fmt::format("'{}' is no OpenGL backend; expected osmesa, egl or auto", text);
  throw InputError(what.empty() ? message : what + ": " + message);
}

std::optional<GlBackend> glBackendFromEnvironment() {
  const char* value = std::getenv("OMNIPITCH_GL");
  if (value == nullptr || *value == '\0') return std::nullopt;
  return parseGlBackend(value, "OMNIPITCH_GL");
}

namespace {

// Opened once per process and never closed: a context may still use it at exit, and
// closing GL drivers is a known source of crashes at exit.
void* openLibrary(const char* soname) {
  void* handle = dlopen(soname, RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) {
    const char* why = dlerror();
    throw InputError(fmt::format("cannot load {}: {}", soname, why ? why : "?"));
  }
  return handle;
}

template <typename F>
F symbol(void* library, const char* library_name, const char* name) {
  void* p = dlsym(library, name);
  if (p == nullptr) throw InputError(fmt::format("{} has no {}", library_name, name));
  return reinterpret_cast<F>(p);
}

bool hasExtension(const char* list, const char* name) {
  if (list == nullptr) return false;
  const std::size_t n = std::strlen(name);
  for (const char* p = std::strstr(list, name); p != nullptr; p = std::strstr(p + n, name)) {
    if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
  }
  return false;
}

}  // namespace

struct GlContext::Impl {
  virtual ~Impl() = default;
  virtual void makeCurrentHere() = 0;
  GlBackend kind = GlBackend::kOsmesa;
  std::string where;  // "osmesa", "egl surfaceless", "egl device 1 (/dev/dri/renderD128)"
  gl::Functions functions;
};

namespace {

constexpr const char* kOsmesaLibrary = "libOSMesa.so.8";

struct OsmesaApi {
  decltype(&OSMesaCreateContextAttribs) create;
  decltype(&OSMesaMakeCurrent) make_current;
  decltype(&OSMesaDestroyContext) destroy;
  decltype(&OSMesaGetProcAddress) get_proc;

  static const OsmesaApi& get() {
    static const OsmesaApi api = [] {
      void* lib = openLibrary(kOsmesaLibrary);
      const char* n = kOsmesaLibrary;
      return OsmesaApi{
          symbol<decltype(&OSMesaCreateContextAttribs)>(lib, n, "OSMesaCreateContextAttribs"),
          symbol<decltype(&OSMesaMakeCurrent)>(lib, n, "OSMesaMakeCurrent"),
          symbol<decltype(&OSMesaDestroyContext)>(lib, n, "OSMesaDestroyContext"),
          symbol<decltype(&OSMesaGetProcAddress)>(lib, n, "OSMesaGetProcAddress")};
    }();
    return api;
  }
};

struct OsmesaContext final : GlContext::Impl {
  const OsmesaApi& api = OsmesaApi::get();
  OSMesaContext ctx = nullptr;
  // OSMesa wants a default buffer even though all drawing goes to FBOs.
  std::vector<unsigned char> buffer = std::vector<unsigned char>(4 * 4 * 4);

  OsmesaContext() {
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
    ctx = api.create(attribs, nullptr);
    if (ctx == nullptr) {
      throw InputError(
          "OSMesa could not create an OpenGL 4.5 core context (is libosmesa6 from Mesa >= 20 "
          "installed?)");
    }
    kind = GlBackend::kOsmesa;
    where = "osmesa";
    makeCurrentHere();
    functions = gl::loadFunctions(
        [this](const char* name) { return reinterpret_cast<void*>(api.get_proc(name)); },
        kOsmesaLibrary);
  }
  ~OsmesaContext() override { api.destroy(ctx); }

  void makeCurrentHere() override {
    if (!api.make_current(ctx, buffer.data(), GL_UNSIGNED_BYTE, 4, 4)) {
      throw InputError("OSMesaMakeCurrent failed");
    }
  }
};

constexpr const char* kEglLibrary = "libEGL.so.1";

struct EglApi {
  PFNEGLGETPROCADDRESSPROC get_proc;
  PFNEGLGETERRORPROC get_error;
  PFNEGLQUERYSTRINGPROC query_string;
  PFNEGLGETPLATFORMDISPLAYPROC get_platform_display;
  PFNEGLINITIALIZEPROC initialize;
  PFNEGLBINDAPIPROC bind_api;
  PFNEGLCHOOSECONFIGPROC choose_config;
  PFNEGLCREATECONTEXTPROC create_context;
  PFNEGLDESTROYCONTEXTPROC destroy_context;
  PFNEGLMAKECURRENTPROC make_current;
  PFNEGLGETCURRENTCONTEXTPROC get_current_context;
  // EGL_EXT_device_enumeration and EGL_EXT_device_query; null where the library lacks them.
  PFNEGLQUERYDEVICESEXTPROC query_devices;
  PFNEGLQUERYDEVICESTRINGEXTPROC query_device_string;

  static const EglApi& get() {
    static const EglApi api = [] {
      void* lib = openLibrary(kEglLibrary);
      const char* n = kEglLibrary;
      EglApi a{};
      a.get_proc = symbol<PFNEGLGETPROCADDRESSPROC>(lib, n, "eglGetProcAddress");
      a.get_error = symbol<PFNEGLGETERRORPROC>(lib, n, "eglGetError");
      a.query_string = symbol<PFNEGLQUERYSTRINGPROC>(lib, n, "eglQueryString");
      a.get_platform_display =
          symbol<PFNEGLGETPLATFORMDISPLAYPROC>(lib, n, "eglGetPlatformDisplay");
      a.initialize = symbol<PFNEGLINITIALIZEPROC>(lib, n, "eglInitialize");
      a.bind_api = symbol<PFNEGLBINDAPIPROC>(lib, n, "eglBindAPI");
      a.choose_config = symbol<PFNEGLCHOOSECONFIGPROC>(lib, n, "eglChooseConfig");
      a.create_context = symbol<PFNEGLCREATECONTEXTPROC>(lib, n, "eglCreateContext");
      a.destroy_context = symbol<PFNEGLDESTROYCONTEXTPROC>(lib, n, "eglDestroyContext");
      a.make_current = symbol<PFNEGLMAKECURRENTPROC>(lib, n, "eglMakeCurrent");
      a.get_current_context = symbol<PFNEGLGETCURRENTCONTEXTPROC>(lib, n, "eglGetCurrentContext");
      const char* client = a.query_string(EGL_NO_DISPLAY, EGL_EXTENSIONS);
      if (hasExtension(client, "EGL_EXT_device_enumeration") &&
          hasExtension(client, "EGL_EXT_device_query")) {
        a.query_devices =
            reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(a.get_proc("eglQueryDevicesEXT"));
        a.query_device_string =
            reinterpret_cast<PFNEGLQUERYDEVICESTRINGEXTPROC>(a.get_proc("eglQueryDeviceStringEXT"));
      }
      return a;
    }();
    return api;
  }

  [[noreturn]] void fail(const char* what) const {
    throw InputError(fmt::format("EGL: {} failed (error {:#06x})", what, get_error()));
  }
};

struct EglContext final : GlContext::Impl {
  const EglApi& api = EglApi::get();
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext ctx = EGL_NO_CONTEXT;

  EglContext() {
    kind = GlBackend::kEgl;
    display = hardwareDisplay();
    if (display == EGL_NO_DISPLAY) {
      where = "egl surfaceless";
      display = api.get_platform_display(EGL_PLATFORM_SURFACELESS_MESA,
                                         reinterpret_cast<void*>(EGL_DEFAULT_DISPLAY), nullptr);
      if (display == EGL_NO_DISPLAY || !api.initialize(display, nullptr, nullptr)) {
        api.fail("a surfaceless display (EGL_MESA_platform_surfaceless)");
      }
    }
    const char* extensions = api.query_string(display, EGL_EXTENSIONS);
    if (!hasExtension(extensions, "EGL_KHR_surfaceless_context")) {
      throw InputError(
          fmt::format("EGL: the display of {} cannot make a context current without a surface "
                      "(no EGL_KHR_surfaceless_context)",
                      where));
    }
    if (!api.bind_api(EGL_OPENGL_API)) api.fail("eglBindAPI(EGL_OPENGL_API)");
    EGLConfig config = EGL_NO_CONFIG_KHR;
    if (!hasExtension(extensions, "EGL_KHR_no_config_context")) {
      const EGLint want[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
      EGLint n = 0;
      if (!api.choose_config(display, want, &config, 1, &n) || n < 1) {
        api.fail("eglChooseConfig (an OpenGL config)");
      }
    }
    const EGLint attribs[] = {EGL_CONTEXT_MAJOR_VERSION,
                              4,
                              EGL_CONTEXT_MINOR_VERSION,
                              5,
                              EGL_CONTEXT_OPENGL_PROFILE_MASK,
                              EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                              EGL_NONE};
    ctx = api.create_context(display, config, EGL_NO_CONTEXT, attribs);
    if (ctx == EGL_NO_CONTEXT) api.fail("an OpenGL 4.5 core context");
    makeCurrentHere();
    functions = gl::loadFunctions(
        [this](const char* name) { return reinterpret_cast<void*>(api.get_proc(name)); },
        kEglLibrary);
  }

  ~EglContext() override {
    if (api.get_current_context() == ctx) {
      api.make_current(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    }
    api.destroy_context(display, ctx);
    // The display stays initialized: it is one per platform and device in the process,
    // and other contexts may be on it.
  }

  void makeCurrentHere() override {
    if (!api.make_current(display, EGL_NO_SURFACE, EGL_NO_SURFACE, ctx)) {
      api.fail("eglMakeCurrent");
    }
  }

  // The first device that is not Mesa's software device, initialized; EGL_NO_DISPLAY when
  // there is none (then the surfaceless platform serves).
  EGLDisplay hardwareDisplay() {
    if (api.query_devices == nullptr) return EGL_NO_DISPLAY;
    EGLint count = 0;
    if (!api.query_devices(0, nullptr, &count) || count <= 0) return EGL_NO_DISPLAY;
    std::vector<EGLDeviceEXT> devices(static_cast<std::size_t>(count));
    if (!api.query_devices(count, devices.data(), &count)) return EGL_NO_DISPLAY;
    for (EGLint i = 0; i < count; ++i) {
      const char* ext = api.query_device_string(devices[i], EGL_EXTENSIONS);
      if (hasExtension(ext, "EGL_MESA_device_software")) continue;
      EGLDisplay d = api.get_platform_display(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr);
      if (d == EGL_NO_DISPLAY || !api.initialize(d, nullptr, nullptr)) continue;
      const char* file = hasExtension(ext, "EGL_EXT_device_drm")
                             ? api.query_device_string(devices[i], EGL_DRM_DEVICE_FILE_EXT)
                             : nullptr;
      where = file ? fmt::format("egl device {} ({})", i, file) : fmt::format("egl device {}", i);
      return d;
    }
    return EGL_NO_DISPLAY;
  }
};

std::unique_ptr<GlContext::Impl> create(GlBackend backend) {
  if (backend == GlBackend::kOsmesa) return std::make_unique<OsmesaContext>();
  return std::make_unique<EglContext>();
}

}  // namespace

GlContext::GlContext(std::optional<GlBackend> backend) {
  if (!backend) backend = glBackendFromEnvironment();
  if (backend) {
    impl_ = create(*backend);
  } else {
    try {
      impl_ = create(GlBackend::kOsmesa);
    } catch (const InputError& osmesa) {
      try {
        impl_ = create(GlBackend::kEgl);
      } catch (const InputError& egl) {
        throw InputError(fmt::format("no OpenGL 4.5 context: {}; {}", osmesa.what(), egl.what()));
      }
    }
  }
  gl::setCurrent(&impl_->functions);
}

GlContext::~GlContext() {
  if (gl::isCurrent(&impl_->functions)) gl::setCurrent(nullptr);
}

void GlContext::makeCurrent() {
  impl_->makeCurrentHere();
  gl::setCurrent(&impl_->functions);
}

GlBackend GlContext::backend() const { return impl_->kind; }

std::string GlContext::description() const {
  const auto* version = reinterpret_cast<const char*>(impl_->functions.glGetString(GL_VERSION));
  const auto* renderer = reinterpret_cast<const char*>(impl_->functions.glGetString(GL_RENDERER));
  return fmt::format("{} on {}, {}", version ? version : "?", renderer ? renderer : "?",
                     impl_->where);
}

}  // namespace omnipitch
