// Shader program and vertex buffer helpers on top of the function table.
#pragma once

#include <string>
#include <vector>

#include "gl_functions.h"

namespace ovallab::render::detail {

// compiles and links a vertex + fragment program; throws with the info log on failure
GLuint build_program(const Gl& gl, const char* name, const char* vertex_src, const char* fragment_src);

// one dynamic vertex buffer that grows as needed (orphaned on each upload: no stalls)
struct StreamBuffer {
  GLuint id = 0;
  size_t capacity = 0;
  void upload(const Gl& gl, const void* data, size_t bytes);
};

}  // namespace ovallab::render::detail
