// The two run-time switches of the contact and grain passes (a rectangular cell, the energy
// budget) as compile-time constants: each pass is one loop with its branches removed.
#pragma once

#include <cstddef>
#include <type_traits>

namespace ovallab::detail {

// chunk(rectangular, energy_budget, c) with both flags as std::integral_constant
template <class Chunk> inline void with_pass_flags(bool rectangular, bool energy_budget, std::size_t c, Chunk&& chunk) {
  if (energy_budget) {
    if (rectangular) chunk(std::true_type{}, std::true_type{}, c);
    else chunk(std::false_type{}, std::true_type{}, c);
  } else {
    if (rectangular) chunk(std::true_type{}, std::false_type{}, c);
    else chunk(std::false_type{}, std::false_type{}, c);
  }
}

}  // namespace ovallab::detail
