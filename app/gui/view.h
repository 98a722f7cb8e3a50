// The scene view of ovallab-gui: the renderer draws the frame (ScenePlots layout) into an
// offscreen framebuffer shown in ImGui's scene window, so the panel never covers the grains and
// the image follows the view's size in framebuffer pixels (high-DPI). Zoom renders the picture
// larger (up to a pixel budget, then magnifies) and pan moves the visible window over it. The
// picture reaches the window by a framebuffer blit under ImGui's (transparent) scene window.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "ovallab/render/renderer.h"

namespace ovallab::gui {

// The few GL calls of the window's own (framebuffer objects), loaded through GLFW.
struct GlFbo;

// An RGBA8 colour texture with a framebuffer around it.
class Offscreen {
 public:
  Offscreen();
  ~Offscreen();
  Offscreen(const Offscreen&) = delete;
  Offscreen& operator=(const Offscreen&) = delete;
  // (re)allocates at this size when it differs; binds the framebuffer for drawing
  void bind(int width, int height);
  static void bind_window();  // the default framebuffer again
  unsigned texture() const { return texture_; }
  unsigned fbo() const { return fbo_; }
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  unsigned fbo_ = 0, texture_ = 0;
  int width_ = 0, height_ = 0;
};

// What hovering a grain shows.
struct GrainInfo {
  int id = -1;
  render::ParticleView grain;
  std::vector<render::ContactView> contacts;
};

class SceneViewPanel {
 public:
  // draws the frame when it or the settings changed, then shows it in the current ImGui window
  // filling the remaining content region; handles zoom (wheel), pan (drag) and hover
  void show(render::Renderer& renderer, const render::Frame& frame, std::uint64_t frame_serial,
            const render::RenderSettings& settings, bool settings_changed, float framebuffer_scale,
            float reserve_bottom = 0);
  // copies the visible part of the picture into the window's framebuffer (before ImGui draws)
  void blit_to_window(int fb_height) const;
  void reset_zoom() { zoom_ = 1.0; centre_u_ = centre_v_ = 0.5; }
  double zoom() const { return zoom_; }
  const std::optional<GrainInfo>& picked() const { return picked_; }
  const std::optional<GrainInfo>& hovered() const { return hovered_; }
  // counts the clicks that picked a grain (or none), and the world point of the last (m)
  int picks() const { return picks_; }
  std::array<double, 2> picked_at() const { return picked_at_; }
  // the cell's corners on the screen, in ImGui's coordinates (x0, y0, x1, y1): tests click there
  std::array<float, 4> cell_on_screen() const { return cell_on_screen_; }
  double draw_ms() const { return draw_ms_; }  // the last redraw of the picture
  double mean_draw_ms() const { return draws_ ? draw_ms_total_ / draws_ : 0; }
  long long draws() const { return draws_; }

 private:
  std::optional<GrainInfo> grain_at(const render::Frame& frame, double fbo_x, double fbo_y) const;

  Offscreen target_;
  render::LayoutBoxes boxes_;
  std::uint64_t drawn_serial_ = 0;
  int drawn_w_ = 0, drawn_h_ = 0;
  double zoom_ = 1.0;                    // displayed magnification of the whole picture
  double centre_u_ = 0.5, centre_v_ = 0.5;  // picture point at the view centre (0..1, top-down)
  std::optional<GrainInfo> hovered_, picked_;
  int picks_ = 0;
  std::array<double, 2> picked_at_{0, 0};
  std::array<float, 4> cell_on_screen_{0, 0, 0, 0};
  struct Blit {
    bool valid = false;
    int sx0 = 0, sy0 = 0, sx1 = 0, sy1 = 0;  // source in the picture (GL rows, bottom-up)
    int dx0 = 0, dy0 = 0, dx1 = 0, dy1 = 0;  // destination in the window (rows top-down)
  } blit_;
  double draw_ms_ = 0, draw_ms_total_ = 0;
  long long draws_ = 0;
};

// clears the window's default framebuffer
void clear_window(float r, float g, float b);
// the window's default framebuffer as top-row-first RGBA, written as PNG
void write_window_png(render::Renderer& renderer, int fb_width, int fb_height, const std::string& path);

}  // namespace ovallab::gui
