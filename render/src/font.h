// DejaVu Sans (embedded at build time) baked by stb_truetype into one texture atlas at a ladder of
// pixel sizes, with ASCII, Greek, sub/superscript digits and a few math signs.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "gl_functions.h"

namespace ovallab::render::detail {

struct GlyphQuad {
  float x0, y0, x1, y1;  // px, y down, relative to the pen on the baseline
  float u0, v0, u1, v1;
  float advance;         // px
};

class Font {
 public:
  // bakes the atlas and uploads it as a single-channel texture; needs a current context
  void init(const Gl& gl);
  void destroy(const Gl& gl);
  GLuint texture() const { return texture_; }

  // glyph of a code point at a pixel size (line height); unknown code points draw as '?'
  GlyphQuad glyph(std::uint32_t codepoint, float size_px) const;
  float ascent(float size_px) const { return ascent_ * size_px; }    // above the baseline
  float descent(float size_px) const { return descent_ * size_px; }  // below, positive

 private:
  struct Baked;
  int nearest_size(float size_px) const;
  GLuint texture_ = 0;
  int atlas_w_ = 0, atlas_h_ = 0;
  std::vector<std::uint32_t> codepoints_;  // sorted
  std::vector<int> sizes_;
  std::vector<std::vector<unsigned char>> packed_;  // stbtt_packedchar arrays, one per size
  float ascent_ = 0.8f, descent_ = 0.2f;            // per pixel of line height
};

// next code point of a UTF-8 string (invalid bytes read as '?')
std::uint32_t next_codepoint(const std::string& s, size_t& i);

}  // namespace ovallab::render::detail
