#include "render_test_util.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "ovallab/engine/oval.h"

namespace ovallab::render::test {

void set_shape(ParticleView& p, double a, double b, double r_end) {
  const OvalShape s = OvalShape::make(a, b, r_end);
  p.a = s.a;
  p.b = s.b;
  p.r_end = s.end_radius;
  p.r_side = s.disk ? 0.0 : s.side_radius;
}

std::array<int, 3> Image::at(int x, int y) const {
  const size_t i = (static_cast<size_t>(y) * width + x) * 4;
  return {rgba[i], rgba[i + 1], rgba[i + 2]};
}

std::array<int, 3> Image::at_world(const SceneView& view, double x, double y) const {
  const auto p = view.to_pixel(x, y);
  return at(static_cast<int>(std::floor(p[0])), static_cast<int>(std::floor(p[1])));
}

int Image::count_near(const std::array<int, 3>& c, int tolerance) const {
  int n = 0;
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) n += near(at(x, y), c, tolerance);
  return n;
}

Renderer& renderer_at(int width, int height) {
  // never destroyed (as render_frame_png's): destroying an osmesa context from a static
  // destructor can run after mesa's own exit teardown and crash
  static OsmesaContext* context = nullptr;
  static Renderer* renderer = nullptr;
  if (!context) {
    context = new OsmesaContext(width, height);
    renderer = new Renderer(OsmesaContext::loader());
  }
  context->resize(width, height);
  return *renderer;
}

Image render(const Frame& frame, const RenderSettings& settings, int width, int height) {
  Renderer& r = renderer_at(width, height);
  r.draw(frame, settings, width, height);
  Image img{width, height, r.read_pixels(width, height)};
  EXPECT_EQ(r.gl_error(), "");
  return img;
}

Image render_figure(const std::vector<RunSeries>& runs, FigureKind kind, int width, int height) {
  Renderer& r = renderer_at(width, height);
  r.draw_figure(runs, kind, width, height);
  Image img{width, height, r.read_pixels(width, height)};
  EXPECT_EQ(r.gl_error(), "");
  return img;
}

RenderSettings plain_settings() {
  RenderSettings s;
  s.layout = Layout::Scene;
  s.header = false;
  s.colour_bar = false;
  s.auto_range = false;
  s.range_min = 0.0;
  s.range_max = 100.0;
  return s;
}

bool near(const std::array<int, 3>& a, const std::array<int, 3>& b, int tolerance) {
  for (int c = 0; c < 3; ++c)
    if (std::abs(a[c] - b[c]) > tolerance) return false;
  return true;
}

std::array<int, 3> rgb(const std::array<std::uint8_t, 3>& c) { return {c[0], c[1], c[2]}; }

std::string str(const std::array<int, 3>& c) {
  // snprintf rather than string concatenation: gcc 12 warns falsely (-Wrestrict) on the latter
  char buf[48];
  std::snprintf(buf, sizeof buf, "(%d, %d, %d)", c[0], c[1], c[2]);
  return buf;
}

}  // namespace ovallab::render::test
