// The canvas drawn with cairo: report figures as PDF and SVG (vectors, text kept as text), from
// the same layouts that GlCanvas draws as PNG. Lines, fills and colours as GlCanvas has them;
// text in the embedded DejaVu Sans (given to cairo through FreeType), measured with the font's own
// unhinted advances as the atlas has them, so the layout is the PNG's.
#pragma once

#include <cairo.h>

#include <functional>
#include <string>
#include <vector>

#include "canvas.h"

namespace ovallab::render::detail {

class CairoCanvas final : public Canvas {
 public:
  // draws on cr (in px: the caller scales it to its surface); keep_text: text is kept as
  // TextLayouts for the caller (SVG's <text> elements) instead of drawn through cairo
  CairoCanvas(cairo_t* cr, bool keep_text);
  ~CairoCanvas() override { finish(); }

  void rect(float x, float y, float w, float h, Rgba c) override;
  void triangle(Point a, Point b, Point c, Rgba colour) override;
  void line(Point a, Point b, float width, Rgba c) override;
  void disk(Point centre, float radius, Rgba c) override;
  float ascent(float size_px) const override;
  float descent(float size_px) const override;

  // strokes or fills the path still open
  void finish();
  const std::vector<TextLayout>& kept_text() const { return kept_; }

 private:
  float advance(std::uint32_t codepoint, float size_px) const override;
  void draw_text(const TextLayout& t) override;
  void source(Rgba c);

  cairo_t* cr_;
  bool keep_text_;
  std::vector<TextLayout> kept_;
  // the path still open: consecutive lines of one width and colour that meet end to start are
  // stroked as one (joins instead of overlapping caps), consecutive triangles of one colour are
  // filled as one (a rose's petals: no seams along their shared edges, no double blending where
  // translucent ones overlap); lines drawn while such triangles are open are stroked after them
  // (a rose's rims over all its petals, not each over its own)
  enum class Open { None, Line, Triangles } open_ = Open::None;
  struct Stroke {
    Point a, b;
    float width;
    Rgba colour;
  };
  std::vector<Stroke> deferred_;
  Point end_{0, 0};
  float open_width_ = 0;
  Rgba open_colour_{0, 0, 0, 0};
};

// the figure drawn on a canvas of width x height px
using Drawing = std::function<void(Canvas&)>;

// writes the drawing as PDF or SVG (path + ".tmp", then renamed: never a truncated file); the
// page is 0.75 pt a pixel (96 px an inch, so a viewer at 100 % shows it as the PNG). SVG text is
// <text> in "DejaVu Sans" (cairo's SVG writes glyph outlines), over the drawing.
enum class VectorFormat { Pdf, Svg };
void write_vector(const Drawing& drawing, int width, int height, VectorFormat format, const std::string& path);

// the drawing rasterised by cairo, top-row-first RGBA8: the layout and colours of the vector
// files, to compare with the PNG's pixels (tests)
std::vector<std::uint8_t> cairo_rgba(const Drawing& drawing, int width, int height);

}  // namespace ovallab::render::detail
