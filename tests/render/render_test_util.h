// Shared helpers of the renderer tests: one OSMesa context per test process, pixel access.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "ovallab/render/osmesa_context.h"
#include "ovallab/render/renderer.h"

namespace ovallab::render::test {

struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgba;
  std::array<int, 3> at(int x, int y) const;
  // the pixel under a world point of a frame's scene view
  std::array<int, 3> at_world(const SceneView& view, double x, double y) const;
  int count_near(const std::array<int, 3>& rgb, int tolerance) const;
};

// the process-wide test context and renderer, resized to (width, height)
Renderer& renderer_at(int width, int height);
// draws a frame / figure and reads it back; fails the test on a GL error
Image render(const Frame& frame, const RenderSettings& settings, int width, int height);
Image render_figure(const std::vector<RunSeries>& runs, FigureKind kind, int width, int height);

// the shape fields of a grain view (a, b, r_end, r_side) as the engine builds that oval
void set_shape(ParticleView& p, double a, double b, double r_end = 0.0);

// settings for pixel tests: scene only, white, no header or colour bar, fixed range 0..100
RenderSettings plain_settings();
bool near(const std::array<int, 3>& a, const std::array<int, 3>& b, int tolerance);
std::array<int, 3> rgb(const std::array<std::uint8_t, 3>& c);
std::string str(const std::array<int, 3>& c);

}  // namespace ovallab::render::test
