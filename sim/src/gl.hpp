#pragma once
// Private: the GL headers and small RAII helpers shared by the renderer's files.

#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>

#include <string>

namespace omnipitch::gl {

/// Throws std::runtime_error("<where>: GL error 0x...") if the GL error flag is set.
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

}  // namespace omnipitch::gl
