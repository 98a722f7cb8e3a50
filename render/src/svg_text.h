// The text of an SVG figure as <text> elements: cairo's SVG surface writes glyphs as outlines,
// which no one can search, select or edit; the figure's text goes in as text instead (libxml2
// edits cairo's file), in DejaVu Sans as the PNG has it.
#pragma once

#include <string>
#include <vector>

#include "canvas.h"

namespace ovallab::render::detail {

// adds the texts (laid out in px) to the SVG file at path, in a group over its drawing, scaled
// by pt_per_px as the drawing is; em_per_px: the font's em per px of line height (a layout's
// sizes are line heights, SVG's font-size is the em)
void add_svg_text(const std::string& path, const std::vector<TextLayout>& texts, double pt_per_px, double em_per_px);

}  // namespace ovallab::render::detail
