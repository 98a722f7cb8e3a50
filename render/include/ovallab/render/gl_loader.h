// How the renderer finds OpenGL functions.
//
// The renderer loads the OpenGL 3.3 core functions it uses through a get-proc-address callback,
// so the same drawing code runs on any context: pass OSMesaGetProcAddress for a headless OSMesa
// context (see OsmesaContext::loader) or glfwGetProcAddress for a GLFW window. Both have exactly
// this signature.
#pragma once

namespace ovallab::render {

using GlProc = void (*)();
using GlLoader = GlProc (*)(const char* name);

}  // namespace ovallab::render
