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
  // gather lists: for grain p, the entries adj[adj_start[p] .. adj_start[p+1]) hold
  // 2 * pair + (p is j), in increasing pair order
  std::vector<std::int32_t> adj_start, adj;

  std::size_t size() const { return i.size(); }
  void resize(std::size_t n);
};

}  // namespace ovallab
