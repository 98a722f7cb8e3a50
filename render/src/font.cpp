#include "font.h"

#include <stb_truetype.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

extern const unsigned char k_dejavu_sans_ttf[];
extern const std::size_t k_dejavu_sans_ttf_size;

namespace ovallab::render::detail {

namespace {

std::vector<std::uint32_t> atlas_codepoints() {
  std::vector<std::uint32_t> cps;
  for (std::uint32_t c = 32; c < 127; ++c) cps.push_back(c);
  for (std::uint32_t c : {0xB0u, 0xB1u, 0xB2u, 0xB3u, 0xB5u, 0xB7u, 0xD7u}) cps.push_back(c);
  for (std::uint32_t c = 0x391; c <= 0x3A9; ++c)
    if (c != 0x3A2) cps.push_back(c);  // capital greek (0x3a2 is unassigned)
  for (std::uint32_t c = 0x3B1; c <= 0x3C9; ++c) cps.push_back(c);  // small greek: ε γ σ ...
  for (std::uint32_t c = 0x2080; c <= 0x2089; ++c) cps.push_back(c);  // subscript digits
  for (std::uint32_t c : {0x2013u, 0x2014u, 0x2022u, 0x2026u, 0x2032u, 0x2212u, 0x2248u, 0x2264u,
                          0x2265u, 0x27E8u, 0x27E9u})
    cps.push_back(c);
  std::sort(cps.begin(), cps.end());
  return cps;
}

}  // namespace

void Font::init(const Gl& gl) {
  stbtt_fontinfo info;
  if (!stbtt_InitFont(&info, k_dejavu_sans_ttf, 0))
    throw std::runtime_error("renderer: the embedded DejaVu Sans font does not parse");
  int asc = 0, desc = 0, gap = 0;
  stbtt_GetFontVMetrics(&info, &asc, &desc, &gap);
  ascent_ = static_cast<float>(asc) / static_cast<float>(asc - desc);
  descent_ = static_cast<float>(-desc) / static_cast<float>(asc - desc);

  codepoints_ = atlas_codepoints();
  // a ladder of sizes ~10 % apart: text is drawn at the nearest one, scaled by at most ~5 %
  sizes_ = {10, 11, 12, 13, 14, 16, 18, 20, 22, 24, 27, 30, 34, 38, 43, 48, 54, 60};
  atlas_w_ = 2048;
  atlas_h_ = 2048;
  std::vector<unsigned char> pixels(static_cast<size_t>(atlas_w_) * atlas_h_, 0);
  stbtt_pack_context pc;
  if (!stbtt_PackBegin(&pc, pixels.data(), atlas_w_, atlas_h_, 0, 1, nullptr))
    throw std::runtime_error("renderer: stbtt_PackBegin failed");
  std::vector<int> cps(codepoints_.begin(), codepoints_.end());
  packed_.clear();
  for (int size : sizes_) {
    // horizontal oversampling sharpens small text placed at fractional pen positions
    stbtt_PackSetOversampling(&pc, size < 24 ? 2 : 1, 1);
    std::vector<unsigned char> chars(sizeof(stbtt_packedchar) * cps.size());
    stbtt_pack_range range{};
    range.font_size = static_cast<float>(size);
    range.array_of_unicode_codepoints = cps.data();
    range.num_chars = static_cast<int>(cps.size());
    range.chardata_for_range = reinterpret_cast<stbtt_packedchar*>(chars.data());
    if (!stbtt_PackFontRanges(&pc, k_dejavu_sans_ttf, 0, &range, 1))
      throw std::runtime_error("renderer: the font atlas is full at size " + std::to_string(size));
    packed_.push_back(std::move(chars));
  }
  stbtt_PackEnd(&pc);

  gl.GenTextures(1, &texture_);
  gl.BindTexture(GL_TEXTURE_2D, texture_);
  gl.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
  gl.TexImage2D(GL_TEXTURE_2D, 0, GL_R8, atlas_w_, atlas_h_, 0, GL_RED, GL_UNSIGNED_BYTE, pixels.data());
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  gl.check("font atlas upload");
}

void Font::destroy(const Gl& gl) {
  if (texture_) gl.DeleteTextures(1, &texture_);
  texture_ = 0;
}

int Font::nearest_size(float size_px) const {
  int best = 0;
  for (int k = 1; k < static_cast<int>(sizes_.size()); ++k)
    if (std::abs(sizes_[k] - size_px) < std::abs(sizes_[best] - size_px)) best = k;
  return best;
}

GlyphQuad Font::glyph(std::uint32_t codepoint, float size_px) const {
  auto it = std::lower_bound(codepoints_.begin(), codepoints_.end(), codepoint);
  if (it == codepoints_.end() || *it != codepoint)
    it = std::lower_bound(codepoints_.begin(), codepoints_.end(), std::uint32_t('?'));
  const int index = static_cast<int>(it - codepoints_.begin());
  const int k = nearest_size(size_px);
  const auto* chars = reinterpret_cast<const stbtt_packedchar*>(packed_[k].data());
  float x = 0, y = 0;
  stbtt_aligned_quad q;
  stbtt_GetPackedQuad(chars, atlas_w_, atlas_h_, index, &x, &y, &q, 0);
  const float s = size_px / static_cast<float>(sizes_[k]);
  return {q.x0 * s, q.y0 * s, q.x1 * s, q.y1 * s, q.s0, q.t0, q.s1, q.t1, x * s};
}

std::uint32_t next_codepoint(const std::string& s, size_t& i) {
  const auto c = static_cast<unsigned char>(s[i++]);
  if (c < 0x80) return c;
  int extra = c >= 0xF0 ? 3 : c >= 0xE0 ? 2 : c >= 0xC0 ? 1 : -1;
  if (extra < 0) return '?';
  std::uint32_t cp = c & (0x3F >> extra);
  for (int k = 0; k < extra; ++k) {
    if (i >= s.size() || (static_cast<unsigned char>(s[i]) & 0xC0) != 0x80) return '?';
    cp = (cp << 6) | (static_cast<unsigned char>(s[i++]) & 0x3F);
  }
  return cp;
}

}  // namespace ovallab::render::detail
