#pragma once
// Private: the GL entry points and small RAII helpers shared by the renderer's files.
//
// No GL library is linked. Each GlContext loads the functions below from its own backend
// (OSMesa's or EGL's GetProcAddress) and makes its table current on the thread, so that
// an OSMesa and an EGL context can live in one process: both libraries export gl* entry
// points of their own, and each only reaches its own contexts.

#include <GL/glcorearb.h>  // types and PFN typedefs only: no GL_GLEXT_PROTOTYPES

#include <functional>
#include <string>

// Every GL function the renderer calls: (name, pointer type).
#define OMNIPITCH_GL_FUNCTIONS(X)                                \
  X(glActiveTexture, PFNGLACTIVETEXTUREPROC)                     \
  X(glAttachShader, PFNGLATTACHSHADERPROC)                       \
  X(glBindBuffer, PFNGLBINDBUFFERPROC)                           \
  X(glBindFramebuffer, PFNGLBINDFRAMEBUFFERPROC)                 \
  X(glBindTexture, PFNGLBINDTEXTUREPROC)                         \
  X(glBindVertexArray, PFNGLBINDVERTEXARRAYPROC)                 \
  X(glBufferData, PFNGLBUFFERDATAPROC)                           \
  X(glCheckFramebufferStatus, PFNGLCHECKFRAMEBUFFERSTATUSPROC)   \
  X(glClear, PFNGLCLEARPROC)                                     \
  X(glClearBufferfv, PFNGLCLEARBUFFERFVPROC)                     \
  X(glClearBufferuiv, PFNGLCLEARBUFFERUIVPROC)                   \
  X(glCompileShader, PFNGLCOMPILESHADERPROC)                     \
  X(glCreateProgram, PFNGLCREATEPROGRAMPROC)                     \
  X(glCreateShader, PFNGLCREATESHADERPROC)                       \
  X(glDeleteBuffers, PFNGLDELETEBUFFERSPROC)                     \
  X(glDeleteFramebuffers, PFNGLDELETEFRAMEBUFFERSPROC)           \
  X(glDeleteProgram, PFNGLDELETEPROGRAMPROC)                     \
  X(glDeleteShader, PFNGLDELETESHADERPROC)                       \
  X(glDeleteTextures, PFNGLDELETETEXTURESPROC)                   \
  X(glDeleteVertexArrays, PFNGLDELETEVERTEXARRAYSPROC)           \
  X(glDepthFunc, PFNGLDEPTHFUNCPROC)                             \
  X(glDisable, PFNGLDISABLEPROC)                                 \
  X(glDrawArrays, PFNGLDRAWARRAYSPROC)                           \
  X(glDrawBuffers, PFNGLDRAWBUFFERSPROC)                         \
  X(glEnable, PFNGLENABLEPROC)                                   \
  X(glEnableVertexAttribArray, PFNGLENABLEVERTEXATTRIBARRAYPROC) \
  X(glFinish, PFNGLFINISHPROC)                                   \
  X(glFramebufferTexture2D, PFNGLFRAMEBUFFERTEXTURE2DPROC)       \
  X(glFramebufferTextureLayer, PFNGLFRAMEBUFFERTEXTURELAYERPROC) \
  X(glGenBuffers, PFNGLGENBUFFERSPROC)                           \
  X(glGenFramebuffers, PFNGLGENFRAMEBUFFERSPROC)                 \
  X(glGenTextures, PFNGLGENTEXTURESPROC)                         \
  X(glGenVertexArrays, PFNGLGENVERTEXARRAYSPROC)                 \
  X(glGetError, PFNGLGETERRORPROC)                               \
  X(glGetProgramInfoLog, PFNGLGETPROGRAMINFOLOGPROC)             \
  X(glGetProgramiv, PFNGLGETPROGRAMIVPROC)                       \
  X(glGetShaderInfoLog, PFNGLGETSHADERINFOLOGPROC)               \
  X(glGetShaderiv, PFNGLGETSHADERIVPROC)                         \
  X(glGetString, PFNGLGETSTRINGPROC)                             \
  X(glGetUniformLocation, PFNGLGETUNIFORMLOCATIONPROC)           \
  X(glLinkProgram, PFNGLLINKPROGRAMPROC)                         \
  X(glPixelStorei, PFNGLPIXELSTOREIPROC)                         \
  X(glReadBuffer, PFNGLREADBUFFERPROC)                           \
  X(glReadPixels, PFNGLREADPIXELSPROC)                           \
  X(glScissor, PFNGLSCISSORPROC)                                 \
  X(glShaderSource, PFNGLSHADERSOURCEPROC)                       \
  X(glTexParameteri, PFNGLTEXPARAMETERIPROC)                     \
  X(glTexStorage2D, PFNGLTEXSTORAGE2DPROC)                       \
  X(glTexStorage3D, PFNGLTEXSTORAGE3DPROC)                       \
  X(glTexSubImage2D, PFNGLTEXSUBIMAGE2DPROC)                     \
  X(glUniform1f, PFNGLUNIFORM1FPROC)                             \
  X(glUniform1i, PFNGLUNIFORM1IPROC)                             \
  X(glUniform1ui, PFNGLUNIFORM1UIPROC)                           \
  X(glUniform2f, PFNGLUNIFORM2FPROC)                             \
  X(glUniform3f, PFNGLUNIFORM3FPROC)                             \
  X(glUniform4f, PFNGLUNIFORM4FPROC)                             \
  X(glUniformMatrix4fv, PFNGLUNIFORMMATRIX4FVPROC)               \
  X(glUseProgram, PFNGLUSEPROGRAMPROC)                           \
  X(glVertexAttribPointer, PFNGLVERTEXATTRIBPOINTERPROC)         \
  X(glViewport, PFNGLVIEWPORTPROC)

namespace omnipitch::gl {

/// One backend's entry points.
struct Functions {
#define OMNIPITCH_GL_MEMBER(name, type) type name = nullptr;
  OMNIPITCH_GL_FUNCTIONS(OMNIPITCH_GL_MEMBER)
#undef OMNIPITCH_GL_MEMBER
};

/// Fills a table from `lookup` (a GetProcAddress); throws InputError naming the
/// first function `backend` does not have.
Functions loadFunctions(const std::function<void*(const char*)>& lookup, const char* backend);

/// The table of the context current on this thread; throws std::logic_error when none is.
const Functions& current();
/// Makes `table` (or none) current on this thread; GlContext::makeCurrent calls it.
void setCurrent(const Functions* table);
/// Whether `table` is the current one on this thread.
bool isCurrent(const Functions* table);

}  // namespace omnipitch::gl

namespace omnipitch {
// The renderer calls glFoo(...) as usual; each call goes to the current table.
#define OMNIPITCH_GL_FORWARD(name, type)             \
  template <typename... Args>                        \
  inline auto name(Args... args) {                   \
    return ::omnipitch::gl::current().name(args...); \
  }
OMNIPITCH_GL_FUNCTIONS(OMNIPITCH_GL_FORWARD)
#undef OMNIPITCH_GL_FORWARD
}  // namespace omnipitch

namespace omnipitch::gl {

/// Throws InternalError("<where>: GL error 0x...") if the GL error flag is set.
void check(const char* where);

/// A linked program from vertex + fragment source; throws with the info log.
GLuint buildProgram(const char* name, const std::string& vertex_src,
                    const std::string& fragment_src);

/// Owns one GL object name and deletes it with `Deleter`.
template <void (*Deleter)(GLuint)>
class Handle {
 public:
  Handle() = default;
  explicit Handle(GLuint id) : id_(id) {}
  ~Handle() { reset(); }
  Handle(Handle&& o) noexcept : id_(o.id_) { o.id_ = 0; }
  Handle& operator=(Handle&& o) noexcept {
    if (this != &o) {
      reset();
      id_ = o.id_;
      o.id_ = 0;
    }
    return *this;
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  GLuint get() const { return id_; }
  void reset() {
    if (id_ != 0) Deleter(id_);
    id_ = 0;
  }

 private:
  GLuint id_ = 0;
};

void deleteTexture(GLuint id);
void deleteBuffer(GLuint id);
void deleteFramebuffer(GLuint id);
void deleteVertexArray(GLuint id);
void deleteProgram(GLuint id);

using Texture = Handle<deleteTexture>;
using Buffer = Handle<deleteBuffer>;
using Framebuffer = Handle<deleteFramebuffer>;
using VertexArray = Handle<deleteVertexArray>;
using Program = Handle<deleteProgram>;

Texture makeTexture();
Buffer makeBuffer();
Framebuffer makeFramebuffer();
VertexArray makeVertexArray();
/// A bound texture of `target` (GL_TEXTURE_2D; GL_TEXTURE_2D_ARRAY, `layers` of `w` x `h`)
/// holding one level of `format`, read at `filter` (minifying and magnifying).
Texture makeTextureStorage(GLenum target, GLenum format, int w, int h, GLint filter,
                           int layers = 1);

}  // namespace omnipitch::gl
