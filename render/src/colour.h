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

}  // namespace ovallab::render::detail
