#include "ovallab/render/renderer.h"

#include <cstring>
#include <stdexcept>

#include "canvas.h"
#include "font.h"
#include "gl_functions.h"
#include "layout.h"
#include "rose.h"
#include "scene_layers.h"

namespace ovallab::render {

struct Renderer::Impl {
  detail::Gl gl;
  detail::Font font;
  detail::GlCanvas canvas;
  detail::SceneLayers layers;
  GLuint empty_vao = 0;

  ~Impl() {
    // the context may be gone already when the owner destroyed it first; only free when current
    if (gl.GetString && gl.GetString(GL_VERSION) != nullptr) {
      layers.destroy(gl);
      canvas.destroy(gl);
      font.destroy(gl);
    }
  }

  // state every draw needs, set each time: the gui's own drawing may have changed it
  void begin(int width, int height, const std::array<float, 3>& background) {
    if (width <= 0 || height <= 0)
      throw std::runtime_error("renderer: the image size must be positive");
    gl.error("previous gl use");  // drain errors that are not ours
    gl.Viewport(0, 0, width, height);
    gl.Disable(GL_DEPTH_TEST);
    gl.Disable(GL_CULL_FACE);
    gl.Disable(GL_SCISSOR_TEST);
    gl.Enable(GL_BLEND);
    gl.BlendEquation(GL_FUNC_ADD);
    // colour: ordinary "over"; alpha: keep the target opaque so read-back alpha is 255
    gl.BlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
    gl.ColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    gl.ClearColor(background[0], background[1], background[2], 1.0f);
    gl.Clear(GL_COLOR_BUFFER_BIT);
  }
};

Renderer::Renderer(GlLoader get_proc) : impl_(std::make_unique<Impl>()) {
  impl_->gl.load(get_proc);
  const char* version = reinterpret_cast<const char*>(impl_->gl.GetString(GL_VERSION));
  if (version == nullptr) throw std::runtime_error("renderer: no current OpenGL context");
  impl_->font.init(impl_->gl);
  impl_->canvas.init(impl_->gl, &impl_->font);
  impl_->layers.init(impl_->gl);
  impl_->gl.check("renderer set-up");
}

Renderer::~Renderer() = default;
Renderer::Renderer(Renderer&&) noexcept = default;
Renderer& Renderer::operator=(Renderer&&) noexcept = default;

void Renderer::draw(const Frame& frame, const RenderSettings& settings, int width, int height) {
  Impl& m = *impl_;
  m.begin(width, height, settings.background);
  const detail::Cell cell = detail::make_cell(frame.cell);
  const LayoutBoxes boxes = layout_boxes(frame, settings, width, height);
  m.layers.draw(m.gl, frame, settings, cell, boxes.view, width, height);
  m.gl.check("scene layers (ovals, chains)");
  m.canvas.clear();
  detail::draw_frame_overlay(m.canvas, frame, settings, boxes, cell, width, height);
  m.canvas.flush(m.gl, width, height);
  m.gl.check("overlay (cell, header, colour bar, plots)");
}

void Renderer::draw_chart(const std::vector<ChartPanel>& panels, int columns, int width, int height) {
  Impl& m = *impl_;
  m.begin(width, height, {1.0f, 1.0f, 1.0f});
  m.canvas.clear();
  detail::draw_chart_canvas(m.canvas, panels, columns, width, height);
  m.canvas.flush(m.gl, width, height);
  m.gl.check("chart");
}

void Renderer::draw_roses(const std::vector<RoseView>& roses, int columns, const std::string& title, int width,
                          int height) {
  Impl& m = *impl_;
  m.begin(width, height, {1.0f, 1.0f, 1.0f});
  m.canvas.clear();
  detail::draw_rose_grid(m.canvas, roses, columns, title, width, height);
  m.canvas.flush(m.gl, width, height);
  m.gl.check("roses");
}

void Renderer::draw_figure(const std::vector<RunSeries>& runs, FigureKind kind, int width, int height) {
  Impl& m = *impl_;
  m.begin(width, height, {1.0f, 1.0f, 1.0f});
  m.canvas.clear();
  detail::draw_figure_canvas(m.canvas, runs, kind, width, height);
  m.canvas.flush(m.gl, width, height);
  m.gl.check("figure");
}

std::vector<std::uint8_t> Renderer::read_pixels(int width, int height) {
  const detail::Gl& gl = impl_->gl;
  const size_t row = static_cast<size_t>(width) * 4;
  std::vector<std::uint8_t> rgba(row * height), swap(row);
  gl.PixelStorei(GL_PACK_ALIGNMENT, 1);
  gl.ReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
  gl.check("read pixels");
  // gl rows run bottom to top; images run top to bottom
  for (int y = 0; y < height / 2; ++y) {
    std::uint8_t* a = rgba.data() + row * y;
    std::uint8_t* b = rgba.data() + row * (height - 1 - y);
    std::memcpy(swap.data(), a, row);
    std::memcpy(a, b, row);
    std::memcpy(b, swap.data(), row);
  }
  return rgba;
}

void Renderer::finish() { impl_->gl.Finish(); }

std::string Renderer::gl_error() { return impl_->gl.error("renderer"); }

}  // namespace ovallab::render
