// Colour quantities, ranges and maps.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "ovallab/render/renderer.h"

namespace ovallab::render::detail {

using Rgba = std::array<std::uint8_t, 4>;

double quantity_value(const ParticleView& p, ColourQuantity q);
// label with unit for the colour bar, in canvas markup (_x subscripts)
std::string quantity_label(ColourQuantity q);
// 0 .. the 98th percentile of values (at least a tiny positive span)
ColourRange auto_range(std::vector<double> values);
Rgba to_rgba(const std::array<std::uint8_t, 3>& rgb, std::uint8_t alpha = 255);
Rgba grey(int level, std::uint8_t alpha = 255);

// A dense scene: grains under 4 px thick (a million on a 4K frame). There the ovals' colours
// (and the colour bar's) are faded halfway to the background and only the strong network's
// chains are drawn, with width and opacity by force, so that the chains read over the grains.
bool dense_scene(const Frame& frame, double px_per_m);
// the mean half-height of the grains in pixels (10 for a frame without grains)
double grain_half_height_px(const Frame& frame, double px_per_m);
Rgba faded(const Rgba& c, const std::array<float, 3>& background);

}  // namespace ovallab::render::detail
