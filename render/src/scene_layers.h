// The scene's instanced layers: ovals (one quad per grain and per straddling image) and force
// chains (one capsule per piece of a chain split at the periodic boundary). One draw call per
// layer and per periodic image of the whole scene.
#pragma once

#include <array>
#include <vector>

#include "colour.h"
#include "gl_program.h"
#include "periodic.h"

namespace ovallab::render::detail {

struct SceneStats {
  size_t ovals_drawn = 0, chain_pieces = 0;
  double mean_fn_N = 0;
};

class SceneLayers {
 public:
  void init(const Gl& gl);
  void destroy(const Gl& gl);
  // draws ovals then chains; view maps world to pixels, (width, height) is the viewport
  SceneStats draw(const Gl& gl, const Frame& frame, const RenderSettings& settings, const Cell& cell,
                  const SceneView& view, int width, int height);

 private:
  struct OvalInstance {
    float x, y, c, s;
    float a, b, r, side_r;
    Rgba colour;
  };
  struct ChainInstance {
    float x0, y0, x1, y1;
    float half_width_px;
    Rgba colour;
  };
  struct Program {
    GLuint id = 0, vao = 0;
    GLint world_to_ndc = -1, m_per_px = -1, offset = -1, h_inv = -1, clip = -1, viewport = -1;
  };
  void build_ovals(const Frame& frame, const RenderSettings& settings, const Cell& cell, bool dense);
  double build_chains(const Frame& frame, const RenderSettings& settings, const Cell& cell, double px_per_m);
  void set_common(const Gl& gl, const Program& p, const Cell& cell, const SceneView& view, int width,
                  int height, bool images) const;

  Program ovals_, chains_;
  StreamBuffer oval_buffer_, chain_buffer_;
  std::vector<OvalInstance> oval_instances_;
  std::vector<ChainInstance> chain_instances_;
  std::vector<std::array<double, 4>> pieces_;
  std::vector<std::array<int, 2>> shifts_;
};

}  // namespace ovallab::render::detail
