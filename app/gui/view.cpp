#include "view.h"

#define GLFW_INCLUDE_NONE
#include <GL/glcorearb.h>
#include <GLFW/glfw3.h>
#include <imgui.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cmath>
#include <stdexcept>

namespace ovallab::gui {

// loaded once, on the GUI thread with the window's context current
struct GlFbo {
  PFNGLGENFRAMEBUFFERSPROC GenFramebuffers;
  PFNGLDELETEFRAMEBUFFERSPROC DeleteFramebuffers;
  PFNGLBINDFRAMEBUFFERPROC BindFramebuffer;
  PFNGLFRAMEBUFFERTEXTURE2DPROC FramebufferTexture2D;
  PFNGLCHECKFRAMEBUFFERSTATUSPROC CheckFramebufferStatus;
  PFNGLGENTEXTURESPROC GenTextures;
  PFNGLDELETETEXTURESPROC DeleteTextures;
  PFNGLBINDTEXTUREPROC BindTexture;
  PFNGLTEXIMAGE2DPROC TexImage2D;
  PFNGLTEXPARAMETERIPROC TexParameteri;
  PFNGLBLITFRAMEBUFFERPROC BlitFramebuffer;
  PFNGLCLEARCOLORPROC ClearColor;
  PFNGLCLEARPROC Clear;
  PFNGLDISABLEPROC Disable;

  static const GlFbo& get() {
    static const GlFbo gl = [] {
      GlFbo g;
      auto load = [](auto& fn, const char* name) {
        fn = reinterpret_cast<std::remove_reference_t<decltype(fn)>>(glfwGetProcAddress(name));
        if (!fn) throw std::runtime_error(std::string("ovallab-gui: no GL function ") + name);
      };
      load(g.GenFramebuffers, "glGenFramebuffers");
      load(g.DeleteFramebuffers, "glDeleteFramebuffers");
      load(g.BindFramebuffer, "glBindFramebuffer");
      load(g.FramebufferTexture2D, "glFramebufferTexture2D");
      load(g.CheckFramebufferStatus, "glCheckFramebufferStatus");
      load(g.GenTextures, "glGenTextures");
      load(g.DeleteTextures, "glDeleteTextures");
      load(g.BindTexture, "glBindTexture");
      load(g.TexImage2D, "glTexImage2D");
      load(g.TexParameteri, "glTexParameteri");
      load(g.BlitFramebuffer, "glBlitFramebuffer");
      load(g.ClearColor, "glClearColor");
      load(g.Clear, "glClear");
      load(g.Disable, "glDisable");
      return g;
    }();
    return gl;
  }
};

Offscreen::Offscreen() = default;

Offscreen::~Offscreen() {
  if (fbo_ == 0) return;
  const GlFbo& gl = GlFbo::get();
  gl.DeleteFramebuffers(1, &fbo_);
  gl.DeleteTextures(1, &texture_);
}

void Offscreen::bind(int width, int height) {
  const GlFbo& gl = GlFbo::get();
  if (fbo_ == 0) {
    gl.GenFramebuffers(1, &fbo_);
    gl.GenTextures(1, &texture_);
  }
  if (width != width_ || height != height_) {
    gl.BindTexture(GL_TEXTURE_2D, texture_);
    gl.TexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, width, height, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    gl.BindTexture(GL_TEXTURE_2D, 0);
    gl.BindFramebuffer(GL_FRAMEBUFFER, fbo_);
    gl.FramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, texture_, 0);
    if (gl.CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      throw std::runtime_error("ovallab-gui: the offscreen framebuffer is incomplete");
    width_ = width;
    height_ = height;
  }
  gl.BindFramebuffer(GL_FRAMEBUFFER, fbo_);
}

void Offscreen::bind_window() { GlFbo::get().BindFramebuffer(GL_FRAMEBUFFER, 0); }

void clear_window(float r, float g, float b) {
  const GlFbo& gl = GlFbo::get();
  gl.BindFramebuffer(GL_FRAMEBUFFER, 0);
  gl.Disable(GL_SCISSOR_TEST);
  gl.ClearColor(r, g, b, 1.0f);
  gl.Clear(GL_COLOR_BUFFER_BIT);
}

void SceneViewPanel::blit_to_window(int fb_height) const {
  if (!blit_.valid) return;
  const GlFbo& gl = GlFbo::get();
  gl.BindFramebuffer(GL_READ_FRAMEBUFFER, target_.fbo());
  gl.BindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
  gl.Disable(GL_SCISSOR_TEST);
  // GL rows run bottom-up in both framebuffers
  gl.BlitFramebuffer(blit_.sx0, blit_.sy0, blit_.sx1, blit_.sy1, blit_.dx0, fb_height - blit_.dy1, blit_.dx1,
                     fb_height - blit_.dy0, GL_COLOR_BUFFER_BIT, zoom_ > 1.0001 ? GL_LINEAR : GL_NEAREST);
  gl.BindFramebuffer(GL_FRAMEBUFFER, 0);
}

namespace {
// the picture is rendered at most this large; beyond it the texture is magnified
constexpr double max_render_pixels = 6.0e6;
constexpr double max_render_side = 4096;
constexpr double max_zoom = 32;
}  // namespace

void SceneViewPanel::show(render::Renderer& renderer, const render::Frame& frame, std::uint64_t frame_serial,
                          const render::RenderSettings& settings, bool settings_changed, float fb_scale,
                          float reserve_bottom) {
  ImVec2 avail = ImGui::GetContentRegionAvail();
  avail.y -= reserve_bottom;  // the timeline's strip below the picture
  const ImVec2 pos = ImGui::GetCursorScreenPos();
  blit_.valid = false;
  if (avail.x < 8 || avail.y < 8) return;
  // the view in framebuffer pixels, so a high-DPI screen gets a sharp picture
  const int view_w = std::max(8, static_cast<int>(std::lround(avail.x * fb_scale)));
  const int view_h = std::max(8, static_cast<int>(std::lround(avail.y * fb_scale)));
  double rs = std::min({zoom_, std::sqrt(max_render_pixels / (double(view_w) * view_h)),
                        max_render_side / std::max(view_w, view_h)});
  rs = std::max(1.0, rs);
  const int w = static_cast<int>(std::lround(view_w * rs)), h = static_cast<int>(std::lround(view_h * rs));
  if (frame_serial != drawn_serial_ || settings_changed || w != drawn_w_ || h != drawn_h_) {
    const auto t0 = std::chrono::steady_clock::now();
    target_.bind(w, h);
    renderer.draw(frame, settings, w, h);
    if (std::getenv("OVALLAB_GUI_PROFILE")) renderer.finish();  // time the drawing itself, not its queueing
    Offscreen::bind_window();
    draw_ms_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    draw_ms_total_ += draw_ms_;
    ++draws_;
    boxes_ = render::layout_boxes(frame, settings, w, h);
    drawn_serial_ = frame_serial;
    drawn_w_ = w;
    drawn_h_ = h;
  }

  // the visible window over the picture, in picture fractions (u right, v down)
  const double f = 1.0 / zoom_;
  centre_u_ = std::clamp(centre_u_, f / 2, 1 - f / 2);
  centre_v_ = std::clamp(centre_v_, f / 2, 1 - f / 2);
  const double u0 = centre_u_ - f / 2, v0 = centre_v_ - f / 2;
  // the picture is copied into the window by blit_to_window() under ImGui's drawing: a blit is
  // far cheaper than a textured quad on a software GL (llvmpipe under Xvfb)
  ImGui::InvisibleButton("##scene", avail, ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight);
  blit_.valid = true;
  blit_.sx0 = int(std::lround(u0 * drawn_w_));
  blit_.sx1 = int(std::lround((u0 + f) * drawn_w_));
  blit_.sy0 = int(std::lround((1 - v0 - f) * drawn_h_));
  blit_.sy1 = int(std::lround((1 - v0) * drawn_h_));
  blit_.dx0 = int(std::lround(pos.x * fb_scale));
  blit_.dy0 = int(std::lround(pos.y * fb_scale));
  blit_.dx1 = blit_.dx0 + view_w;
  blit_.dy1 = blit_.dy0 + view_h;

  const ImGuiIO& io = ImGui::GetIO();
  auto to_picture = [&](ImVec2 m) {
    return std::array<double, 2>{u0 + (m.x - pos.x) / avail.x * f, v0 + (m.y - pos.y) / avail.y * f};
  };
  auto to_screen = [&](double x_m, double y_m) {  // world -> screen, through the layout's view
    const auto px = boxes_.view.to_pixel(x_m, y_m);
    return ImVec2(float(pos.x + (px[0] / drawn_w_ - u0) / f * avail.x),
                  float(pos.y + (px[1] / drawn_h_ - v0) / f * avail.y));
  };
  hovered_.reset();
  if (ImGui::IsItemHovered()) {
    const auto uv = to_picture(io.MousePos);
    if (io.MouseWheel != 0) {  // zoom about the point under the mouse
      const double z = std::clamp(zoom_ * std::pow(1.25, io.MouseWheel), 1.0, max_zoom);
      const double mx = (io.MousePos.x - pos.x) / avail.x, my = (io.MousePos.y - pos.y) / avail.y;
      centre_u_ = uv[0] - mx / z + 0.5 / z;
      centre_v_ = uv[1] - my / z + 0.5 / z;
      zoom_ = z;
    }
    if (ImGui::IsMouseDragging(ImGuiMouseButton_Left, 2.0f) || ImGui::IsMouseDragging(ImGuiMouseButton_Right, 2.0f)) {
      centre_u_ -= io.MouseDelta.x / avail.x * f;
      centre_v_ -= io.MouseDelta.y / avail.y * f;
    }
    if (ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left)) reset_zoom();
    hovered_ = grain_at(frame, uv[0] * drawn_w_, uv[1] * drawn_h_);
    if (ImGui::IsMouseReleased(ImGuiMouseButton_Left) && ImGui::GetMouseDragDelta(ImGuiMouseButton_Left).x == 0 &&
        ImGui::GetMouseDragDelta(ImGuiMouseButton_Left).y == 0) {
      picked_ = hovered_;
      ++picks_;
      const double px = uv[0] * drawn_w_, py = uv[1] * drawn_h_;
      picked_at_ = {(px - boxes_.view.origin_x) / boxes_.view.scale_px_per_m, (boxes_.view.origin_y - py) / boxes_.view.scale_px_per_m};
    }
  }
  {
    const ImVec2 a = to_screen(0, 0), b = to_screen(frame.cell[0] + frame.cell[2], frame.cell[1] + frame.cell[3]);
    cell_on_screen_ = {std::min(a.x, b.x), std::min(a.y, b.y), std::max(a.x, b.x), std::max(a.y, b.y)};
  }
  // follow the picked grain into the new frame (same id), so its numbers stay live
  if (picked_ && picked_->id < static_cast<int>(frame.particles.size())) {
    const auto& g = frame.particles[static_cast<std::size_t>(picked_->id)];
    picked_->grain = g;
    picked_->contacts.clear();
    for (const auto& c : frame.contacts)
      if (c.i == picked_->id || c.j == picked_->id) picked_->contacts.push_back(c);
    // outline it on top of the image
    ImDrawList* dl = ImGui::GetWindowDrawList();
    dl->PushClipRect(pos, ImVec2(pos.x + avail.x, pos.y + avail.y), true);
    ImVec2 pts[48];
    for (int k = 0; k < 48; ++k) {
      const double t = 2 * M_PI * k / 48, bx = g.a * std::cos(t), by = g.b * std::sin(t);
      pts[k] = to_screen(g.x + bx * std::cos(g.theta) - by * std::sin(g.theta),
                         g.y + bx * std::sin(g.theta) + by * std::cos(g.theta));
    }
    dl->AddPolyline(pts, 48, IM_COL32(255, 40, 40, 255), ImDrawFlags_Closed, 2.0f);
    dl->PopClipRect();
  } else {
    picked_.reset();
  }
}

std::optional<GrainInfo> SceneViewPanel::grain_at(const render::Frame& frame, double px, double py) const {
  if (!boxes_.scene.contains(px, py) || boxes_.view.scale_px_per_m <= 0) return std::nullopt;
  const double x = (px - boxes_.view.origin_x) / boxes_.view.scale_px_per_m;
  const double y = (boxes_.view.origin_y - py) / boxes_.view.scale_px_per_m;
  // minimum image through the cell matrix H = [h0 h1], so periodic images pick their grain
  const double h00 = frame.cell[0], h10 = frame.cell[1], h01 = frame.cell[2], h11 = frame.cell[3];
  const double det = h00 * h11 - h01 * h10;
  if (det == 0) return std::nullopt;
  int best = -1;
  double best_r = 1.0;
  for (std::size_t k = 0; k < frame.particles.size(); ++k) {
    const auto& g = frame.particles[k];
    double dx = x - g.x, dy = y - g.y;
    const double s0 = (h11 * dx - h01 * dy) / det, s1 = (-h10 * dx + h00 * dy) / det;
    const double r0 = std::round(s0), r1 = std::round(s1);
    dx -= h00 * r0 + h01 * r1;
    dy -= h10 * r0 + h11 * r1;
    // inside the grain: the ellipse through the oval's tips is close enough for picking
    const double bx = dx * std::cos(g.theta) + dy * std::sin(g.theta);
    const double by = -dx * std::sin(g.theta) + dy * std::cos(g.theta);
    const double r = (bx * bx) / (g.a * g.a) + (by * by) / (g.b * g.b);
    if (r <= best_r) {
      best_r = r;
      best = static_cast<int>(k);
    }
  }
  if (best < 0) return std::nullopt;
  GrainInfo info;
  info.id = best;
  info.grain = frame.particles[static_cast<std::size_t>(best)];
  for (const auto& c : frame.contacts)
    if (c.i == best || c.j == best) info.contacts.push_back(c);
  return info;
}

void write_window_png(render::Renderer& renderer, int fb_width, int fb_height, const std::string& path) {
  Offscreen::bind_window();
  render::write_png(path, fb_width, fb_height, renderer.read_pixels(fb_width, fb_height));
}

}  // namespace ovallab::gui
