// Rose diagrams on the canvas: polar histograms of directions (contact normals by count and by
// mean normal force, long axes), with the reference circle of an isotropic fabric and the
// second-order Fourier fit dashed over them.
#pragma once

#include <string>
#include <vector>

#include "canvas.h"

namespace ovallab::render::detail {

// one rose in a box: title on top, the rose, its legend and note below
void draw_rose(Canvas& canvas, const PixelRect& box, const RoseView& rose, float font_px);
// roses in a grid of `columns` over the whole image, with a title over it
void draw_rose_grid(Canvas& canvas, const std::vector<RoseView>& roses, int columns, const std::string& title, int width,
                    int height);

}  // namespace ovallab::render::detail
