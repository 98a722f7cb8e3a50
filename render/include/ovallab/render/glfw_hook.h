// Header-only hook for drawing into a GLFW window (include only where GLFW is used).
//
// The GUI creates the window itself; before glfwCreateWindow it calls
// request_glfw_core_profile(), and after glfwMakeContextCurrent it constructs the renderer with
// Renderer renderer(glfw_loader()). The renderer then draws into whatever framebuffer is bound
// (the window's default one, or an FBO of the GUI) and does not restore GL state.
#pragma once

#include <GLFW/glfw3.h>

#include "ovallab/render/gl_loader.h"

namespace ovallab::render {

inline void request_glfw_core_profile() {
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
}

inline GlLoader glfw_loader() { return &glfwGetProcAddress; }

}  // namespace ovallab::render
