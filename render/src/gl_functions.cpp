#include "gl_functions.h"

#include <stdexcept>

namespace ovallab::render::detail {

void Gl::load(GlLoader get_proc) {
  if (get_proc == nullptr) throw std::runtime_error("renderer: no GL get-proc-address callback");
#define OVALLAB_GL_LOAD(type, name)                                                      \
  name = reinterpret_cast<type>(get_proc("gl" #name));                                   \
  if (name == nullptr)                                                                   \
    throw std::runtime_error("renderer: OpenGL function gl" #name " not found; "   \
                             "is an OpenGL 3.3 core context current?");
  OVALLAB_GL_FUNCTIONS(OVALLAB_GL_LOAD)
#undef OVALLAB_GL_LOAD
}

static const char* error_name(GLenum e) {
  switch (e) {
    case GL_INVALID_ENUM: return "GL_INVALID_ENUM";
    case GL_INVALID_VALUE: return "GL_INVALID_VALUE";
    case GL_INVALID_OPERATION: return "GL_INVALID_OPERATION";
    case GL_INVALID_FRAMEBUFFER_OPERATION: return "GL_INVALID_FRAMEBUFFER_OPERATION";
    case GL_OUT_OF_MEMORY: return "GL_OUT_OF_MEMORY";
    default: return "unknown GL error";
  }
}

std::string Gl::error(const char* where) const {
  GLenum first = GetError();
  if (first == GL_NO_ERROR) return {};
  // drain the rest so the next check starts clean
  for (int k = 0; k < 16 && GetError() != GL_NO_ERROR; ++k) {
  }
  return std::string(error_name(first)) + " after " + where;
}

void Gl::check(const char* where) const {
  std::string e = error(where);
  if (!e.empty()) throw std::runtime_error("renderer: " + e);
}

}  // namespace ovallab::render::detail
