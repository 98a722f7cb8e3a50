#include "gl_program.h"

#include <stdexcept>

namespace ovallab::render::detail {

static GLuint compile(const Gl& gl, GLenum kind, const char* name, const char* src) {
  GLuint s = gl.CreateShader(kind);
  gl.ShaderSource(s, 1, &src, nullptr);
  gl.CompileShader(s);
  GLint ok = 0;
  gl.GetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[4096] = {};
    gl.GetShaderInfoLog(s, sizeof log, nullptr, log);
    gl.DeleteShader(s);
    throw std::runtime_error(std::string("renderer: shader '") + name + "' (" +
                             (kind == GL_VERTEX_SHADER ? "vertex" : "fragment") +
                             ") failed to compile:\n" + log);
  }
  return s;
}

GLuint build_program(const Gl& gl, const char* name, const char* vertex_src, const char* fragment_src) {
  GLuint vs = compile(gl, GL_VERTEX_SHADER, name, vertex_src);
  GLuint fs = compile(gl, GL_FRAGMENT_SHADER, name, fragment_src);
  GLuint p = gl.CreateProgram();
  gl.AttachShader(p, vs);
  gl.AttachShader(p, fs);
  gl.LinkProgram(p);
  gl.DeleteShader(vs);
  gl.DeleteShader(fs);
  GLint ok = 0;
  gl.GetProgramiv(p, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[4096] = {};
    gl.GetProgramInfoLog(p, sizeof log, nullptr, log);
    gl.DeleteProgram(p);
    throw std::runtime_error(std::string("renderer: program '") + name + "' failed to link:\n" + log);
  }
  return p;
}

void StreamBuffer::upload(const Gl& gl, const void* data, size_t bytes) {
  if (id == 0) gl.GenBuffers(1, &id);
  gl.BindBuffer(GL_ARRAY_BUFFER, id);
  if (bytes > capacity) capacity = bytes + bytes / 2;
  gl.BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(capacity), nullptr, GL_STREAM_DRAW);
  if (bytes > 0) gl.BufferSubData(GL_ARRAY_BUFFER, 0, static_cast<GLsizeiptr>(bytes), data);
}

}  // namespace ovallab::render::detail
