#include "ovallab/engine/grain_order.h"

#include <algorithm>
#include <cstdlib>
#include <numeric>
#include <random>

#include "ovallab/engine/cell.h"

namespace ovallab {
namespace {

// the distance along the Hilbert curve of cell (x, y) of a 2^bits square (the classic
// rotate-and-flip walk from the largest quadrant down)
std::uint64_t hilbert_distance(std::uint32_t x, std::uint32_t y, int bits) {
  std::uint64_t d = 0;
  for (std::uint32_t s = std::uint32_t{1} << (bits - 1); s > 0; s >>= 1) {
    const std::uint32_t rx = (x & s) ? 1 : 0, ry = (y & s) ? 1 : 0;
    d += static_cast<std::uint64_t>(s) * s * ((3 * rx) ^ ry);
    if (ry == 0) {  // turn the quadrant so the curve runs on
      if (rx == 1) {
        x = s - 1 - (x & (s - 1));
        y = s - 1 - (y & (s - 1));
      }
      std::swap(x, y);
    }
  }
  return d;
}

}  // namespace

std::vector<std::int32_t> hilbert_order(const ParticleState& state, int bits) {
  bits = std::clamp(bits, 1, 31);
  const std::size_t n = state.sx.size();
  const double side = static_cast<double>(std::uint32_t{1} << bits);
  std::vector<std::uint64_t> key(n);
  for (std::size_t p = 0; p < n; ++p) {
    const auto cell = [&](double s) {
      return static_cast<std::uint32_t>(std::min(side - 1, std::floor(wrap_unit(s) * side)));
    };
    key[p] = hilbert_distance(cell(state.sx[p]), cell(state.sy[p]), bits);
  }
  std::vector<std::int32_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::int32_t a, std::int32_t b) { return key[a] < key[b]; });
  return order;
}

std::vector<std::int32_t> shuffled_order(std::size_t n, std::uint64_t seed) {
  std::vector<std::int32_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::mt19937_64 rng(seed);
  // Fisher-Yates by hand: std::shuffle's draws are not the same on every standard library
  for (std::size_t k = n; k > 1; --k) std::swap(order[k - 1], order[rng() % k]);
  return order;
}

double mean_pair_gap(const PairList& pairs) {
  double gap = 0;
  for (std::size_t e = 0; e < pairs.size(); ++e) gap += std::abs(pairs.i[e] - pairs.j[e]);
  return gap / static_cast<double>(std::max<std::size_t>(1, pairs.size()));
}

}  // namespace ovallab
