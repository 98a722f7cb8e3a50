#include "scene_layers.h"

#include <algorithm>
#include <cmath>

#include "shaders.h"

namespace ovallab::render::detail {

void SceneLayers::init(const Gl& gl) {
  auto locate = [&](Program& p) {
    p.world_to_ndc = gl.GetUniformLocation(p.id, "u_world_to_ndc");
    p.m_per_px = gl.GetUniformLocation(p.id, "u_m_per_px");
    p.offset = gl.GetUniformLocation(p.id, "u_offset");
    p.h_inv = gl.GetUniformLocation(p.id, "u_h_inv");
    p.clip = gl.GetUniformLocation(p.id, "u_clip");
    p.viewport = gl.GetUniformLocation(p.id, "u_viewport");
    gl.GenVertexArrays(1, &p.vao);
    gl.BindVertexArray(p.vao);
  };
  auto instanced = [&](GLuint index, GLint n, GLenum type, GLboolean norm, GLsizei stride, size_t at) {
    gl.EnableVertexAttribArray(index);
    gl.VertexAttribPointer(index, n, type, norm, stride, reinterpret_cast<void*>(at));
    gl.VertexAttribDivisor(index, 1);
  };

  ovals_.id = build_program(gl, "ovals", k_oval_vs, k_oval_fs);
  locate(ovals_);
  oval_buffer_.upload(gl, nullptr, sizeof(OvalInstance) * 1024);
  instanced(0, 4, GL_FLOAT, GL_FALSE, sizeof(OvalInstance), 0);
  instanced(1, 4, GL_FLOAT, GL_FALSE, sizeof(OvalInstance), 16);
  instanced(2, 4, GL_UNSIGNED_BYTE, GL_TRUE, sizeof(OvalInstance), 32);

  chains_.id = build_program(gl, "chains", k_chain_vs, k_chain_fs);
  locate(chains_);
  chain_buffer_.upload(gl, nullptr, sizeof(ChainInstance) * 1024);
  instanced(0, 4, GL_FLOAT, GL_FALSE, sizeof(ChainInstance), 0);
  instanced(1, 1, GL_FLOAT, GL_FALSE, sizeof(ChainInstance), 16);
  instanced(2, 4, GL_UNSIGNED_BYTE, GL_TRUE, sizeof(ChainInstance), 20);
  gl.BindVertexArray(0);
}

void SceneLayers::destroy(const Gl& gl) {
  for (Program* p : {&ovals_, &chains_}) {
    if (p->id) gl.DeleteProgram(p->id);
    if (p->vao) gl.DeleteVertexArrays(1, &p->vao);
    *p = Program{};
  }
  for (StreamBuffer* b : {&oval_buffer_, &chain_buffer_}) {
    if (b->id) gl.DeleteBuffers(1, &b->id);
    *b = StreamBuffer{};
  }
}

void SceneLayers::build_ovals(const Frame& frame, const RenderSettings& settings, const Cell& cell, bool dense) {
  oval_instances_.clear();
  const ColourRange range = colour_range(frame, settings);
  const double span = range.max - range.min;
  for (const ParticleView& p : frame.particles) {
    const double t = span != 0.0 ? (quantity_value(p, settings.colour_by) - range.min) / span : 0.0;
    Rgba colour = to_rgba(colour_map_rgb(settings.colour_map, t));
    if (dense) colour = faded(colour, settings.background);
    // wrap the centre into the cell, then add the images of grains that cross a face
    auto s = cell.to_frac(p.x, p.y);
    const auto w = cell.to_world(s[0] - std::floor(s[0]), s[1] - std::floor(s[1]));
    const OvalInstance base{static_cast<float>(w[0]), static_cast<float>(w[1]),
                            static_cast<float>(std::cos(p.theta)), static_cast<float>(std::sin(p.theta)),
                            static_cast<float>(p.a), static_cast<float>(p.b), static_cast<float>(p.r_end),
                            static_cast<float>(p.r_side), colour};
    oval_instances_.push_back(base);
    shifts_.clear();
    straddle_images(cell, w[0], w[1], p.a, shifts_);
    for (const auto& n : shifts_) {
      const auto d = cell.to_world(n[0], n[1]);
      OvalInstance image = base;
      image.x = static_cast<float>(w[0] + d[0]);
      image.y = static_cast<float>(w[1] + d[1]);
      oval_instances_.push_back(image);
    }
  }
}

double SceneLayers::build_chains(const Frame& frame, const RenderSettings& settings, const Cell& cell,
                                 double px_per_m) {
  chain_instances_.clear();
  double sum = 0;
  int n = 0;
  std::vector<double> fns;
  for (const ContactView& c : frame.contacts)
    if (c.fn_N > 0) {
      sum += c.fn_N;
      ++n;
      fns.push_back(c.fn_N);
    }
  if (n == 0) return 0.0;
  const double mean = sum / n;
  const double fn_max = auto_range(fns).max;
  // widths follow the grains below ~12 px of grain thickness, and stay under 0.4 of it, so the
  // ovals under the chains stay visible when the scene is zoomed out
  const double b_px = grain_half_height_px(frame, px_per_m);
  const double max_w = std::max(1.0, std::min(settings.chain_max_width_px, 0.8 * b_px));
  const double w_mean = settings.chain_width_px * std::min(1.0, b_px / 6.0);
  const Rgba dark{25, 25, 30, 255};  // opaque: overlapping pieces at a centre do not darken
  // a dense scene (colour.h): every chain at the least width would be one dark mesh over all
  // the grains, and no chain would read. There only the strong network is drawn (fn > <fn>), its
  // width and opacity growing with the force, so the strongest chains stand out as lines over
  // the faded grains, as in a photoelastic picture.
  const bool dense = dense_scene(frame, px_per_m);
  for (const ContactView& c : frame.contacts) {
    if (!(c.fn_N > 0)) continue;
    if ((settings.strong_chains_only || dense) && c.fn_N <= mean) continue;
    const double load = c.fn_N / mean;
    const double width = dense ? std::clamp(0.5 * load, 0.75, std::max(1.5, 2.0 * b_px))
                               : std::clamp(w_mean * load, 0.6, max_w);
    Rgba colour = settings.chain_colour == ChainColour::Dark
                      ? dark
                      : to_rgba(colour_map_rgb(settings.chain_colour_map, c.fn_N / fn_max), 240);
    if (dense) colour[3] = static_cast<std::uint8_t>(255.0 * std::clamp(0.15 + 0.85 * (load - 1.0) / 2.0, 0.15, 1.0));
    pieces_.clear();
    auto s = cell.to_frac(c.xi, c.yi);
    const auto w = cell.to_world(s[0] - std::floor(s[0]), s[1] - std::floor(s[1]));
    split_periodic(cell, w[0], w[1], c.lx, c.ly, pieces_);
    for (const auto& q : pieces_)
      chain_instances_.push_back({static_cast<float>(q[0]), static_cast<float>(q[1]), static_cast<float>(q[2]),
                                  static_cast<float>(q[3]), static_cast<float>(0.5 * width), colour});
  }
  return mean;
}

void SceneLayers::set_common(const Gl& gl, const Program& p, const Cell& cell, const SceneView& view,
                             int width, int height, bool images) const {
  // ndc = world * scale + offset, from px = origin + s (x, -y)
  const double s = view.scale_px_per_m;
  gl.UseProgram(p.id);
  gl.Uniform4f(p.world_to_ndc, static_cast<float>(2 * s / width), static_cast<float>(2 * s / height),
               static_cast<float>(2 * view.origin_x / width - 1), static_cast<float>(1 - 2 * view.origin_y / height));
  gl.Uniform1f(p.m_per_px, static_cast<float>(1.0 / s));
  gl.Uniform4f(p.h_inv, static_cast<float>(cell.h_inv[0]), static_cast<float>(cell.h_inv[1]),
               static_cast<float>(cell.h_inv[2]), static_cast<float>(cell.h_inv[3]));
  if (images) gl.Uniform4f(p.clip, -1, -1, 2, 2);
  else gl.Uniform4f(p.clip, 0, 0, 1, 1);
  if (p.viewport >= 0) gl.Uniform2f(p.viewport, static_cast<float>(width), static_cast<float>(height));
  gl.BindVertexArray(p.vao);
}

SceneStats SceneLayers::draw(const Gl& gl, const Frame& frame, const RenderSettings& settings, const Cell& cell,
                             const SceneView& view, int width, int height) {
  SceneStats stats;
  const int reach = settings.periodic_images ? 1 : 0;
  auto each_image = [&](const Program& p, GLenum mode, GLsizei vertices, GLsizei count) {
    for (int i = -reach; i <= reach; ++i)
      for (int j = -reach; j <= reach; ++j) {
        const auto d = cell.to_world(i, j);
        gl.Uniform2f(p.offset, static_cast<float>(d[0]), static_cast<float>(d[1]));
        gl.DrawArraysInstanced(mode, 0, vertices, count);
      }
  };
  if (settings.draw_ovals && !frame.particles.empty()) {
    build_ovals(frame, settings, cell, dense_scene(frame, view.scale_px_per_m));
    set_common(gl, ovals_, cell, view, width, height, settings.periodic_images);
    oval_buffer_.upload(gl, oval_instances_.data(), oval_instances_.size() * sizeof(OvalInstance));
    each_image(ovals_, GL_TRIANGLE_STRIP, 4, static_cast<GLsizei>(oval_instances_.size()));
    stats.ovals_drawn = oval_instances_.size();
  }
  if (settings.draw_chains && !frame.contacts.empty()) {
    stats.mean_fn_N = build_chains(frame, settings, cell, view.scale_px_per_m);
    if (!chain_instances_.empty()) {
      set_common(gl, chains_, cell, view, width, height, settings.periodic_images);
      chain_buffer_.upload(gl, chain_instances_.data(), chain_instances_.size() * sizeof(ChainInstance));
      each_image(chains_, GL_TRIANGLE_STRIP, 4, static_cast<GLsizei>(chain_instances_.size()));
    }
    stats.chain_pieces = chain_instances_.size();
  }
  gl.BindVertexArray(0);
  return stats;
}

}  // namespace ovallab::render::detail
