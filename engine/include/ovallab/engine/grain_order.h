// Orders of the grains for Simulation::reordered: along a Hilbert curve over the cell (grains
// near in space near in memory), or shuffled (the worst case: a packing whose grains have all
// moved away from where they were numbered).
#pragma once

#include <cstdint>
#include <vector>

#include "ovallab/engine/pairs.h"
#include "ovallab/engine/particles.h"

namespace ovallab {

// the grains by their distance along a Hilbert curve of 2^bits x 2^bits cells over the unit
// square of fractional positions (wrapped); ties keep the old order
std::vector<std::int32_t> hilbert_order(const ParticleState& state, int bits = 16);
// a permutation of 0 .. n-1 from the seed (the same seed, the same order)
std::vector<std::int32_t> shuffled_order(std::size_t n, std::uint64_t seed);
// the mean distance in memory, in grains, between the two grains of a candidate pair
double mean_pair_gap(const PairList& pairs);

}  // namespace ovallab
