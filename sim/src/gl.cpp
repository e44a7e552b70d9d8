#include "gl.hpp"

#include <fmt/format.h>

#include <stdexcept>
#include <vector>

#include "omnipitch/common/error.hpp"

namespace omnipitch::gl {

namespace {
thread_local const Functions* t_current = nullptr;
}  // namespace

Functions loadFunctions(const std::function<void*(const char*)>& lookup, const char* backend) {
  Functions f;
#define OMNIPITCH_GL_LOAD(name, type)                                              \
  f.name = reinterpret_cast<type>(lookup(#name));                                  \
  if (f.name == nullptr) {                                                         \
    throw InputError(fmt::format("{} has no OpenGL function {}", backend, #name)); \
  }
  OMNIPITCH_GL_FUNCTIONS(OMNIPITCH_GL_LOAD)
#undef OMNIPITCH_GL_LOAD
  return f;
}

const Functions& current() {
  if (t_current == nullptr) throw std::logic_error("no OpenGL context is current on this thread");
  return *t_current;
}

void setCurrent(const Functions* table) { t_current = table; }
bool isCurrent(const Functions* table) { return t_current == table; }

void check(const char* where) {
  const GLenum e = glGetError();
  if (e != GL_NO_ERROR) {
    throw InternalError(fmt::format("{}: GL error {:#06x}", where, e));
  }
}

namespace {
GLuint compile(const char* name, GLenum type, const std::string& src) {
  const GLuint s = glCreateShader(type);
  const char* text = src.c_str();
  glShaderSource(s, 1, &text, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    GLint len = 0;
    glGetShaderiv(s, GL_INFO_LOG_LENGTH, &len);
    std::vector<char> log(static_cast<std::size_t>(len) + 1);
    glGetShaderInfoLog(s, len, nullptr, log.data());
    glDeleteShader(s);
    throw InternalError(std::string("shader '") + name + "' does not compile: " + log.data());
  }
  return s;
}
}  // namespace

GLuint buildProgram(const char* name, const std::string& vertex_src,
                    const std::string& fragment_src) {
  const GLuint vs = compile(name, GL_VERTEX_SHADER, vertex_src);
  const GLuint fs = compile(name, GL_FRAGMENT_SHADER, fragment_src);
  const GLuint p = glCreateProgram();
  glAttachShader(p, vs);
  glAttachShader(p, fs);
  glLinkProgram(p);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = 0;
  glGetProgramiv(p, GL_LINK_STATUS, &ok);
  if (!ok) {
    GLint len = 0;
    glGetProgramiv(p, GL_INFO_LOG_LENGTH, &len);
    std::vector<char> log(static_cast<std::size_t>(len) + 1);
    glGetProgramInfoLog(p, len, nullptr, log.data());
    glDeleteProgram(p);
    throw InternalError(std::string("program '") + name + "' does not link: " + log.data());
  }
  return p;
}

void deleteTexture(GLuint id) { glDeleteTextures(1, &id); }
void deleteBuffer(GLuint id) { glDeleteBuffers(1, &id); }
void deleteFramebuffer(GLuint id) { glDeleteFramebuffers(1, &id); }
void deleteVertexArray(GLuint id) { glDeleteVertexArrays(1, &id); }
void deleteProgram(GLuint id) { glDeleteProgram(id); }

namespace {
template <typename H>
H generate(void (*gen)(GLsizei, GLuint*)) {
  GLuint id = 0;
  gen(1, &id);
  return H(id);
}
}  // namespace

Texture makeTexture() { return generate<Texture>(current().glGenTextures); }
Buffer makeBuffer() { return generate<Buffer>(current().glGenBuffers); }
Framebuffer makeFramebuffer() { return generate<Framebuffer>(current().glGenFramebuffers); }
VertexArray makeVertexArray() { return generate<VertexArray>(current().glGenVertexArrays); }

Texture makeTextureStorage(GLenum target, GLenum format, int w, int h, GLint filter, int layers) {
  Texture tex = makeTexture();
  glBindTexture(target, tex.get());
  if (target == GL_TEXTURE_2D_ARRAY)
    glTexStorage3D(target, 1, format, w, h, layers);
  else
    glTexStorage2D(target, 1, format, w, h);
  glTexParameteri(target, GL_TEXTURE_MIN_FILTER, filter);
  glTexParameteri(target, GL_TEXTURE_MAG_FILTER, filter);
  return tex;
}

}  // namespace omnipitch::gl
