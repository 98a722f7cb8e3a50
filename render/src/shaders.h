// GLSL 3.30 core sources, embedded in the binary.
#pragma once

namespace ovallab::render::detail {

extern const char* const k_oval_vs;
extern const char* const k_oval_fs;
extern const char* const k_chain_vs;
extern const char* const k_chain_fs;
extern const char* const k_canvas_vs;
extern const char* const k_canvas_fs;

}  // namespace ovallab::render::detail
