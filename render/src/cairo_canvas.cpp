#include "cairo_canvas.h"

#include <cairo-ft.h>
#include <cairo-pdf.h>
#include <cairo-svg.h>
#include <ft2build.h>
#include FT_FREETYPE_H
#include <stb_truetype.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <utility>
#include <stdexcept>

#include "svg_text.h"

extern const unsigned char k_dejavu_sans_ttf[];
extern const std::size_t k_dejavu_sans_ttf_size;

namespace ovallab::render::detail {
namespace {

constexpr double kPtPerPx = 0.75;  // 96 px an inch, as CSS has it

// the embedded DejaVu Sans: stb_truetype's metrics (the atlas's, without the atlas) and the
// face cairo draws with, made once and kept for the process (as the headless GL context is)
struct EmbeddedFont {
  stbtt_fontinfo info{};
  float ascent = 0.8f, descent = 0.2f;  // per px of line height (ascent + descent), as Font has them
  float em_per_px = 1.0f;               // cairo's font size (the em) per px of line height
  cairo_font_face_t* face = nullptr;
};

const EmbeddedFont& embedded_font() {
  static const EmbeddedFont* font = [] {
    auto* f = new EmbeddedFont;
    if (!stbtt_InitFont(&f->info, k_dejavu_sans_ttf, 0))
      throw std::runtime_error("renderer: the embedded DejaVu Sans font does not parse");
    int asc = 0, desc = 0, gap = 0;
    stbtt_GetFontVMetrics(&f->info, &asc, &desc, &gap);
    f->ascent = static_cast<float>(asc) / static_cast<float>(asc - desc);
    f->descent = static_cast<float>(-desc) / static_cast<float>(asc - desc);
    f->em_per_px = stbtt_ScaleForPixelHeight(&f->info, 1.0f) / stbtt_ScaleForMappingEmToPixels(&f->info, 1.0f);
    FT_Library library = nullptr;
    FT_Face face = nullptr;
    if (FT_Init_FreeType(&library) != 0 ||
        FT_New_Memory_Face(library, k_dejavu_sans_ttf, static_cast<FT_Long>(k_dejavu_sans_ttf_size), 0, &face) != 0)
      throw std::runtime_error("renderer: FreeType cannot open the embedded DejaVu Sans font");
    f->face = cairo_ft_font_face_create_for_ft_face(face, 0);
    if (cairo_font_face_status(f->face) != CAIRO_STATUS_SUCCESS)
      throw std::runtime_error("renderer: cairo cannot use the embedded DejaVu Sans font");
    return f;
  }();
  return *font;
}

}  // namespace

CairoCanvas::CairoCanvas(cairo_t* cr, bool keep_text) : cr_(cr), keep_text_(keep_text) {
  const EmbeddedFont& font = embedded_font();
  cairo_set_font_face(cr_, font.face);
  // the outlines' own advances, as the atlas measures them: no hinting of shapes or metrics
  cairo_font_options_t* options = cairo_font_options_create();
  cairo_font_options_set_hint_style(options, CAIRO_HINT_STYLE_NONE);
  cairo_font_options_set_hint_metrics(options, CAIRO_HINT_METRICS_OFF);
  cairo_set_font_options(cr_, options);
  cairo_font_options_destroy(options);
}

void CairoCanvas::source(Rgba c) { cairo_set_source_rgba(cr_, c[0] / 255.0, c[1] / 255.0, c[2] / 255.0, c[3] / 255.0); }

void CairoCanvas::finish() {
  if (open_ == Open::Triangles) {
    source(open_colour_);
    cairo_set_fill_rule(cr_, CAIRO_FILL_RULE_WINDING);  // triangles turned alike: their union
    cairo_fill(cr_);
    open_ = Open::None;
    std::vector<Stroke> lines;
    lines.swap(deferred_);
    for (const Stroke& l : lines) line(l.a, l.b, l.width, l.colour);
  }
  if (open_ == Open::Line) {
    source(open_colour_);
    cairo_set_line_width(cr_, open_width_);
    cairo_set_line_cap(cr_, CAIRO_LINE_CAP_SQUARE);  // GlCanvas's lines end square
    cairo_set_line_join(cr_, CAIRO_LINE_JOIN_ROUND);
    cairo_stroke(cr_);
    open_ = Open::None;
  }
}

void CairoCanvas::rect(float x, float y, float w, float h, Rgba c) {
  finish();
  cairo_rectangle(cr_, x, y, w, h);
  source(c);
  cairo_fill(cr_);
}

void CairoCanvas::triangle(Point a, Point b, Point c, Rgba colour) {
  if (open_ != Open::Triangles || colour != open_colour_) {
    finish();
    open_ = Open::Triangles;
    open_colour_ = colour;
  }
  // every triangle the same way round, so that the winding rule fills their union once
  if ((b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x) < 0) std::swap(b, c);
  cairo_move_to(cr_, a.x, a.y);
  cairo_line_to(cr_, b.x, b.y);
  cairo_line_to(cr_, c.x, c.y);
  cairo_close_path(cr_);
}

void CairoCanvas::line(Point a, Point b, float width, Rgba c) {
  if (std::hypot(b.x - a.x, b.y - a.y) < 1e-6f) return;  // as GlCanvas: a point draws nothing
  if (open_ == Open::Triangles) {
    deferred_.push_back({a, b, width, c});
    return;
  }
  if (open_ == Open::Line && width == open_width_ && c == open_colour_ && a.x == end_.x && a.y == end_.y) {
    cairo_line_to(cr_, b.x, b.y);
    end_ = b;
    return;
  }
  finish();
  cairo_move_to(cr_, a.x, a.y);
  cairo_line_to(cr_, b.x, b.y);
  open_ = Open::Line;
  end_ = b;
  open_width_ = width;
  open_colour_ = c;
}

void CairoCanvas::disk(Point centre, float radius, Rgba c) {
  finish();
  cairo_new_sub_path(cr_);
  cairo_arc(cr_, centre.x, centre.y, radius, 0, 2 * M_PI);
  source(c);
  cairo_fill(cr_);
}

float CairoCanvas::ascent(float size_px) const { return embedded_font().ascent * size_px; }
float CairoCanvas::descent(float size_px) const { return embedded_font().descent * size_px; }

float CairoCanvas::advance(std::uint32_t codepoint, float size_px) const {
  const EmbeddedFont& font = embedded_font();
  int advance = 0, bearing = 0;
  stbtt_GetCodepointHMetrics(&font.info, static_cast<int>(codepoint), &advance, &bearing);
  return static_cast<float>(advance) * stbtt_ScaleForPixelHeight(&font.info, size_px);
}

void CairoCanvas::draw_text(const TextLayout& t) {
  finish();
  if (keep_text_) {
    kept_.push_back(t);
    return;
  }
  source(t.colour);
  for (const TextRun& r : t.runs) {
    if (r.text.empty()) continue;
    cairo_save(cr_);
    cairo_translate(cr_, t.x, t.y);
    if (t.vertical) cairo_rotate(cr_, -M_PI / 2);  // along the text is up the page
    cairo_set_font_size(cr_, r.size_px * embedded_font().em_per_px);
    cairo_move_to(cr_, r.pen, r.baseline);
    cairo_show_text(cr_, clean_utf8(r.text).c_str());  // invalid UTF-8 would stop the whole drawing
    cairo_restore(cr_);
  }
}

namespace {

// the drawing on a white page of width x height px, through the surface's context
std::vector<TextLayout> draw_page(cairo_surface_t* surface, const Drawing& drawing, int width, int height, double scale,
                                  bool keep_text, const std::string& what) {
  cairo_t* cr = cairo_create(surface);
  cairo_scale(cr, scale, scale);
  cairo_rectangle(cr, 0, 0, width, height);  // the PNG's white
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_fill(cr);
  std::vector<TextLayout> text;
  try {
    CairoCanvas canvas(cr, keep_text);
    drawing(canvas);
    canvas.finish();
    text = canvas.kept_text();
  } catch (...) {
    cairo_destroy(cr);
    throw;
  }
  const cairo_status_t status = cairo_status(cr);
  cairo_destroy(cr);
  if (status != CAIRO_STATUS_SUCCESS)
    throw std::runtime_error("renderer: cairo failed drawing " + what + ": " + cairo_status_to_string(status));
  return text;
}

}  // namespace

void write_vector(const Drawing& drawing, int width, int height, VectorFormat format, const std::string& path) {
  if (width <= 0 || height <= 0) throw std::runtime_error("renderer: the image size must be positive");
  // write beside the target, then rename: readers never see a truncated file
  const std::string tmp = path + ".tmp";
  const double w_pt = kPtPerPx * width, h_pt = kPtPerPx * height;
  cairo_surface_t* surface = format == VectorFormat::Pdf ? cairo_pdf_surface_create(tmp.c_str(), w_pt, h_pt)
                                                         : cairo_svg_surface_create(tmp.c_str(), w_pt, h_pt);
  const auto fail = [&](const std::string& why) {
    cairo_surface_destroy(surface);
    std::remove(tmp.c_str());
    throw std::runtime_error("renderer: cannot write " + tmp + ": " + why);
  };
  if (cairo_surface_status(surface) != CAIRO_STATUS_SUCCESS)
    fail(std::string(cairo_status_to_string(cairo_surface_status(surface))) + " (missing directory or disk full?)");
  if (format == VectorFormat::Pdf) cairo_pdf_surface_set_metadata(surface, CAIRO_PDF_METADATA_CREATOR, "ovallab");
  std::vector<TextLayout> text;
  try {
    text = draw_page(surface, drawing, width, height, kPtPerPx, format == VectorFormat::Svg, path);
  } catch (const std::exception& e) {
    fail(e.what());
  }
  cairo_surface_finish(surface);  // writes the file
  if (cairo_surface_status(surface) != CAIRO_STATUS_SUCCESS)
    fail(std::string(cairo_status_to_string(cairo_surface_status(surface))) + " (disk full?)");
  cairo_surface_destroy(surface);
  try {
    if (format == VectorFormat::Svg) add_svg_text(tmp, text, kPtPerPx, embedded_font().em_per_px);
  } catch (...) {
    std::remove(tmp.c_str());
    throw;
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw std::runtime_error("renderer: cannot rename " + tmp + " to " + path);
  }
}

std::vector<std::uint8_t> cairo_rgba(const Drawing& drawing, int width, int height) {
  cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, width, height);
  draw_page(surface, drawing, width, height, 1.0, false, "an image");
  cairo_surface_flush(surface);
  // ARGB32 is premultiplied, one native-endian word a pixel; the page is opaque
  const unsigned char* data = cairo_image_surface_get_data(surface);
  const int stride = cairo_image_surface_get_stride(surface);
  std::vector<std::uint8_t> rgba(static_cast<std::size_t>(width) * height * 4);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      std::uint32_t p;
      std::memcpy(&p, data + static_cast<std::size_t>(y) * stride + 4 * x, 4);
      std::uint8_t* o = rgba.data() + (static_cast<std::size_t>(y) * width + x) * 4;
      o[0] = (p >> 16) & 0xFF, o[1] = (p >> 8) & 0xFF, o[2] = p & 0xFF, o[3] = p >> 24;
    }
  cairo_surface_destroy(surface);
  return rgba;
}

}  // namespace ovallab::render::detail
