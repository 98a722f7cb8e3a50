// The 2d drawing surface in pixels (top-left origin, y down): solid shapes and text, drawn by
// OpenGL (GlCanvas) or cairo (CairoCanvas, cairo_canvas.h).
#pragma once

#include <cstdint>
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

// s as valid UTF-8 without control characters (each bad byte a '?'): cairo and XML take no other
std::string clean_utf8(const std::string& s);

// s cut in its middle with "..." (between code points) until width(s) <= max_w: a long scene
// title keeps its start and its end
std::string fit_text(const std::string& s, float max_w, const std::function<float(const std::string&)>& width);

// text laid out once by Canvas::text, for every backend: runs of one size each, with their pen
// position along the text and their baseline across it, in text space anchored at (x, y)
struct TextRun {
  std::string text;
  float pen, baseline, size_px;  // px
};
struct TextLayout {
  float x, y;            // the anchor (px)
  Align h;               // how the text sits on it along the text
  bool vertical;         // rotated 90 degrees counter-clockwise
  float size_px;         // the base size
  float baseline;        // of the base size, across the text (runs lift from it)
  float width;           // px
  Rgba colour;
  std::vector<TextRun> runs;
};

// The drawing surface of the layouts (plots, figures, roses, a frame's overlay): solid shapes
// and text, in pixels. GlCanvas draws it with OpenGL (frames, PNG figures, the GUI), CairoCanvas
// with cairo (PDF and SVG figures): one figure description, two backends. Text is laid out here
// from the backend's font metrics, so both place it alike.
class Canvas {
 public:
  virtual ~Canvas() = default;

  virtual void rect(float x, float y, float w, float h, Rgba c) = 0;
  void rect_outline(float x, float y, float w, float h, float width, Rgba c);
  virtual void triangle(Point a, Point b, Point c, Rgba colour) = 0;
  // a line of the given width (px) with square ends
  virtual void line(Point a, Point b, float width, Rgba c) = 0;
  void polyline(const std::vector<Point>& points, float width, Rgba c);
  virtual void disk(Point centre, float radius, Rgba c) = 0;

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
  virtual float ascent(float size_px) const = 0;   // above the baseline
  virtual float descent(float size_px) const = 0;  // below, positive

 protected:
  // the pen's advance (px) past a code point at a size
  virtual float advance(std::uint32_t codepoint, float size_px) const = 0;
  virtual void draw_text(const TextLayout& t) = 0;

 private:
  struct Run {
    std::string text;
    int shift;  // 0 base line, -1 subscript, +1 superscript
  };
  static std::vector<Run> parse(const std::string& s, bool plain);
};

// The canvas as one vertex buffer drawn with one call over the scene layers; edges smoothed
// over a pixel, text from the font atlas.
class GlCanvas final : public Canvas {
 public:
  void init(const Gl& gl, const Font* font);
  void destroy(const Gl& gl);
  void clear() { vertices_.clear(); }

  void rect(float x, float y, float w, float h, Rgba c) override;
  void triangle(Point a, Point b, Point c, Rgba colour) override;
  void line(Point a, Point b, float width, Rgba c) override;
  void disk(Point centre, float radius, Rgba c) override;
  float ascent(float size_px) const override { return font_->ascent(size_px); }
  float descent(float size_px) const override { return font_->descent(size_px); }

  // uploads and draws everything with one call; viewport in px
  void flush(const Gl& gl, int width, int height);

 private:
  struct Vertex {
    float x, y, u, v;
    Rgba colour;
  };
  float advance(std::uint32_t codepoint, float size_px) const override { return font_->glyph(codepoint, size_px).advance; }
  void draw_text(const TextLayout& t) override;
  void solid(Point p, float aa_u, float aa_v, Rgba c) { vertices_.push_back({p.x, p.y, aa_u, aa_v, c}); }

  const Font* font_ = nullptr;
  std::vector<Vertex> vertices_;
  GLuint program_ = 0, vao_ = 0;
  GLint u_viewport_ = -1, u_atlas_ = -1;
  StreamBuffer buffer_;
};

}  // namespace ovallab::render::detail
