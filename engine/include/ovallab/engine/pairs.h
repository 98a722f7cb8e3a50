// Candidate pairs (a Verlet list with skin) with their contact history and the results of
// the last force evaluation, in flat arrays keyed by pair (i < j).
#pragma once

#include <cstdint>
#include <vector>

namespace ovallab {

struct PairList {
  // pair identity: grain i, grain j and the image shift of j in unwrapped fractional
  // coordinates, fixed between builds
  std::vector<std::int32_t> i, j, kx, ky;
  // contact history: it survives rebuilds by pair id; a contact that opens forgets it
  std::vector<double> ft;              // tangential force along the current tangent (N)
  std::vector<std::uint8_t> touching;  // in contact at the last evaluation
  std::vector<std::uint8_t> sliding;
  // the arc pair of the last contact (4 * arc of i + arc of j), a hint that saves the
  // narrow phase its search; 0xFF: none
  std::vector<std::uint8_t> arcs;
  // the last evaluation (valid where touching)
  std::vector<double> overlap, fn, nx, ny;
  std::vector<double> cx, cy;          // contact point relative to the centre of i (m)
  std::vector<double> lx, ly;          // branch vector, centre of i to image of j (m)
  // gather lists. Pairs are sorted by i, so grain p is i of the pairs [i_start[p],
  // i_start[p+1]); it is j of the pairs j_pairs[j_start[p] .. j_start[p+1]), in increasing
  // order. Those all have i < p and come before the first, so the j list then the i range
  // visits p's pairs in increasing pair order: a fixed order of summation.
  std::vector<std::int32_t> i_start, j_start, j_pairs;

  std::size_t size() const { return i.size(); }
  void resize(std::size_t n);
};

}  // namespace ovallab
