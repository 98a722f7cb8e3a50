#include "canvas.h"

#include <cmath>

#include "shaders.h"

namespace ovallab::render::detail {

namespace {
constexpr float k_solid = -1.0e6f;  // uv.x of a solid vertex without edge smoothing
constexpr float k_script_scale = 0.7f;
}  // namespace

void GlCanvas::init(const Gl& gl, const Font* font) {
  font_ = font;
  program_ = build_program(gl, "canvas", k_canvas_vs, k_canvas_fs);
  u_viewport_ = gl.GetUniformLocation(program_, "u_viewport");
  u_atlas_ = gl.GetUniformLocation(program_, "u_atlas");
  gl.GenVertexArrays(1, &vao_);
  gl.BindVertexArray(vao_);
  buffer_.upload(gl, nullptr, 1 << 16);
  gl.EnableVertexAttribArray(0);
  gl.VertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, sizeof(Vertex), reinterpret_cast<void*>(0));
  gl.EnableVertexAttribArray(1);
  gl.VertexAttribPointer(1, 2, GL_FLOAT, GL_FALSE, sizeof(Vertex), reinterpret_cast<void*>(8));
  gl.EnableVertexAttribArray(2);
  gl.VertexAttribPointer(2, 4, GL_UNSIGNED_BYTE, GL_TRUE, sizeof(Vertex), reinterpret_cast<void*>(16));
  gl.BindVertexArray(0);
}

void GlCanvas::destroy(const Gl& gl) {
  if (program_) gl.DeleteProgram(program_);
  if (vao_) gl.DeleteVertexArrays(1, &vao_);
  if (buffer_.id) gl.DeleteBuffers(1, &buffer_.id);
  program_ = vao_ = buffer_.id = 0;
}

void GlCanvas::rect(float x, float y, float w, float h, Rgba c) {
  triangle({x, y}, {x + w, y}, {x + w, y + h}, c);
  triangle({x, y}, {x + w, y + h}, {x, y + h}, c);
}

void Canvas::rect_outline(float x, float y, float w, float h, float width, Rgba c) {
  // drawn inside the box so it stays within its pixels
  rect(x, y, w, width, c);
  rect(x, y + h - width, w, width, c);
  rect(x, y + width, width, h - 2 * width, c);
  rect(x + w - width, y + width, width, h - 2 * width, c);
}

void GlCanvas::triangle(Point a, Point b, Point c, Rgba colour) {
  solid(a, k_solid, 0, colour);
  solid(b, k_solid, 0, colour);
  solid(c, k_solid, 0, colour);
}

void GlCanvas::line(Point a, Point b, float width, Rgba c) {
  const float dx = b.x - a.x, dy = b.y - a.y;
  const float len = std::sqrt(dx * dx + dy * dy);
  if (len < 1e-6f) return;
  const float hw = 0.5f * width;
  const float tx = dx / len, ty = dy / len, nx = -ty, ny = tx;
  // quad one pixel wider than the line; the across coordinate fades the last pixel
  const float e = hw + 1.0f, u = -1.0f - (hw + 0.5f);
  const Point a0{a.x - tx * hw + nx * e, a.y - ty * hw + ny * e}, a1{a.x - tx * hw - nx * e, a.y - ty * hw - ny * e};
  const Point b0{b.x + tx * hw + nx * e, b.y + ty * hw + ny * e}, b1{b.x + tx * hw - nx * e, b.y + ty * hw - ny * e};
  solid(a0, u, e, c);
  solid(a1, u, -e, c);
  solid(b1, u, -e, c);
  solid(a0, u, e, c);
  solid(b1, u, -e, c);
  solid(b0, u, e, c);
}

void Canvas::polyline(const std::vector<Point>& points, float width, Rgba c) {
  for (size_t k = 1; k < points.size(); ++k) line(points[k - 1], points[k], width, c);
}

void GlCanvas::disk(Point centre, float radius, Rgba c) {
  const int n = std::max(12, static_cast<int>(radius * 2.0f));
  Point prev{centre.x + radius, centre.y};
  for (int k = 1; k <= n; ++k) {
    const float t = 6.2831853f * static_cast<float>(k) / static_cast<float>(n);
    const Point p{centre.x + radius * std::cos(t), centre.y + radius * std::sin(t)};
    triangle(centre, prev, p, c);
    line(prev, p, 1.0f, c);  // smooth rim
    prev = p;
  }
}

std::vector<Canvas::Run> Canvas::parse(const std::string& s, bool plain) {
  std::vector<Run> runs{{"", 0}};
  if (plain) {
    runs[0].text = s;
    return runs;
  }
  for (size_t i = 0; i < s.size(); ++i) {
    const char ch = s[i];
    if ((ch == '_' || ch == '^') && i + 1 < s.size()) {
      Run r{"", ch == '_' ? -1 : 1};
      if (s[i + 1] == '{') {
        const size_t close = s.find('}', i + 2);
        const size_t end = close == std::string::npos ? s.size() : close;
        r.text = s.substr(i + 2, end - i - 2);
        i = end;
      } else {
        // one utf-8 code point
        size_t j = i + 1;
        next_codepoint(s, j);
        r.text = s.substr(i + 1, j - i - 1);
        i = j - 1;
      }
      runs.push_back(r);
      runs.push_back({"", 0});
    } else {
      runs.back().text += ch;
    }
  }
  return runs;
}

float Canvas::text_width(const std::string& s, float size_px, bool plain) const {
  float w = 0;
  for (const Run& r : parse(s, plain)) {
    const float size = r.shift == 0 ? size_px : size_px * k_script_scale;
    for (size_t i = 0; i < r.text.size();) w += advance(next_codepoint(r.text, i), size);
  }
  return w;
}

std::string clean_utf8(const std::string& s) {
  std::string out;
  for (std::size_t i = 0; i < s.size();) {
    std::uint32_t cp = next_codepoint(s, i);
    if (cp < 0x20 || cp == 0x7F || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) cp = '?';
    if (cp < 0x80) {
      out += static_cast<char>(cp);
    } else if (cp < 0x800) {
      out += static_cast<char>(0xC0 | (cp >> 6));
      out += static_cast<char>(0x80 | (cp & 0x3F));
    } else if (cp < 0x10000) {
      out += static_cast<char>(0xE0 | (cp >> 12));
      out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (cp & 0x3F));
    } else {
      out += static_cast<char>(0xF0 | (cp >> 18));
      out += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
      out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (cp & 0x3F));
    }
  }
  return out;
}

std::string fit_text(const std::string& s, float max_w, const std::function<float(const std::string&)>& width) {
  if (width(s) <= max_w) return s;
  // the code points' byte offsets, to cut between them
  std::vector<std::size_t> at;
  for (std::size_t i = 0; i < s.size(); ++i)
    if ((static_cast<unsigned char>(s[i]) & 0xC0) != 0x80) at.push_back(i);
  at.push_back(s.size());
  const std::size_t n = at.size() - 1;
  for (std::size_t cut = 1; cut < n; ++cut) {
    const std::size_t head = (n - cut) / 2;
    const std::string t = s.substr(0, at[head]) + "..." + s.substr(at[head + cut]);
    if (width(t) <= max_w) return t;
  }
  return "...";
}

float Canvas::text(const std::string& s, float x, float y, float size_px, Rgba c, Align h, Align v,
                   bool vertical, bool plain) {
  const float w = text_width(s, size_px, plain);
  // the box is [0, w] along the text and [-ascent, descent] across; align it on the anchor
  const float asc = ascent(size_px), desc = descent(size_px);
  float pen = h == Align::Start ? 0.0f : h == Align::Centre ? -0.5f * w : -w;
  float base = v == Align::Start ? asc : v == Align::Centre ? 0.5f * (asc - desc) : -desc;
  TextLayout t{x, y, h, vertical, size_px, base, w, c, {}};
  for (const Run& r : parse(s, plain)) {
    const float size = r.shift == 0 ? size_px : size_px * k_script_scale;
    const float lift = r.shift == 0 ? 0.0f : r.shift < 0 ? 0.18f * size_px : -0.38f * size_px;
    t.runs.push_back({r.text, pen, base + lift, size});
    for (size_t i = 0; i < r.text.size();) pen += advance(next_codepoint(r.text, i), size);
  }
  draw_text(t);
  return w;
}

void GlCanvas::draw_text(const TextLayout& t) {
  const float x = t.x, y = t.y;
  for (const TextRun& r : t.runs) {
    float pen = r.pen;
    for (size_t i = 0; i < r.text.size();) {
      const GlyphQuad g = font_->glyph(next_codepoint(r.text, i), r.size_px);
      // corners in text space (along, across), then rotated if vertical
      auto place = [&](float along, float across) -> Point {
        const float a = pen + along, b = r.baseline + across;
        return t.vertical ? Point{x + b, y - a} : Point{x + a, y + b};
      };
      if (g.x1 > g.x0) {
        const Point p00 = place(g.x0, g.y0), p10 = place(g.x1, g.y0);
        const Point p11 = place(g.x1, g.y1), p01 = place(g.x0, g.y1);
        vertices_.push_back({p00.x, p00.y, g.u0, g.v0, t.colour});
        vertices_.push_back({p10.x, p10.y, g.u1, g.v0, t.colour});
        vertices_.push_back({p11.x, p11.y, g.u1, g.v1, t.colour});
        vertices_.push_back({p00.x, p00.y, g.u0, g.v0, t.colour});
        vertices_.push_back({p11.x, p11.y, g.u1, g.v1, t.colour});
        vertices_.push_back({p01.x, p01.y, g.u0, g.v1, t.colour});
      }
      pen += g.advance;
    }
  }
}

void GlCanvas::flush(const Gl& gl, int width, int height) {
  if (vertices_.empty()) return;
  gl.UseProgram(program_);
  gl.Uniform2f(u_viewport_, static_cast<float>(width), static_cast<float>(height));
  gl.Uniform1i(u_atlas_, 0);
  gl.ActiveTexture(GL_TEXTURE0);
  gl.BindTexture(GL_TEXTURE_2D, font_->texture());
  gl.BindVertexArray(vao_);
  buffer_.upload(gl, vertices_.data(), vertices_.size() * sizeof(Vertex));
  gl.DrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(vertices_.size()));
  gl.BindVertexArray(0);
  vertices_.clear();
}

}  // namespace ovallab::render::detail
