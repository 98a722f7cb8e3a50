// A 2d draw list in pixels (top-left origin, y down): solid shapes with smoothed edges and text,
// all in one vertex buffer drawn with one call, over the scene layers.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "colour.h"
#include "font.h"
#include "gl_program.h"

namespace ovallab::render::detail {

enum class Align { Start, Centre, End };  // horizontal: left/centre/right; vertical: top/middle/bottom

struct Point {
  float x, y;
};

// s cut in its middle with "..." (between code points) until width(s) <= max_w: a long scene
// title keeps its start and its end
std::string fit_text(const std::string& s, float max_w, const std::function<float(const std::string&)>& width);

class Canvas {
 public:
  void init(const Gl& gl, const Font* font);
  void destroy(const Gl& gl);
  void clear() { vertices_.clear(); }

  void rect(float x, float y, float w, float h, Rgba c);
  void rect_outline(float x, float y, float w, float h, float width, Rgba c);
  void triangle(Point a, Point b, Point c, Rgba colour);
  // a line of the given width (px) with smoothed sides and square ends
  void line(Point a, Point b, float width, Rgba c);
  void polyline(const std::vector<Point>& points, float width, Rgba c);
  void disk(Point centre, float radius, Rgba c);

  // text with light markup: _x or _{xy} is a subscript, ^x or ^{xy} a superscript; plain = true
  // draws the string as is (user labels). Anchor (x, y) aligned by h and v; vertical = rotated
  // 90 degrees counter-clockwise (y-axis labels). Returns the advance width (px).
  float text(const std::string& s, float x, float y, float size_px, Rgba c, Align h = Align::Start,
             Align v = Align::Start, bool vertical = false, bool plain = false);
  float text_width(const std::string& s, float size_px, bool plain = false) const;
  // plain s, cut in the middle with "..." until it fits in max_w px (a long scene title keeps
  // its start and its end)
  std::string fitted(const std::string& s, float size_px, float max_w) const {
    return fit_text(s, max_w, [&](const std::string& t) { return text_width(t, size_px, true); });
  }
  float ascent(float size_px) const { return font_->ascent(size_px); }

  // uploads and draws everything with one call; viewport in px
  void flush(const Gl& gl, int width, int height);

 private:
  struct Vertex {
    float x, y, u, v;
    Rgba colour;
  };
  struct Run {
    std::string text;
    int shift;  // 0 base line, -1 subscript, +1 superscript
  };
  static std::vector<Run> parse(const std::string& s, bool plain);
  void solid(Point p, float aa_u, float aa_v, Rgba c) { vertices_.push_back({p.x, p.y, aa_u, aa_v, c}); }

  const Font* font_ = nullptr;
  std::vector<Vertex> vertices_;
  GLuint program_ = 0, vao_ = 0;
  GLint u_viewport_ = -1, u_atlas_ = -1;
  StreamBuffer buffer_;
};

}  // namespace ovallab::render::detail
