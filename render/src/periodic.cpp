#include "periodic.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ovallab::render::detail {

Cell make_cell(const double cell[4]) {
  Cell c;
  c.h = {cell[0], cell[1], cell[2], cell[3]};
  const double det = cell[0] * cell[3] - cell[2] * cell[1];
  const double size = std::abs(cell[0]) + std::abs(cell[1]) + std::abs(cell[2]) + std::abs(cell[3]);
  if (!(std::abs(det) > 1e-12 * size * size))
    throw std::runtime_error("renderer: the periodic cell matrix is singular");
  c.h_inv = {cell[3] / det, -cell[2] / det, -cell[1] / det, cell[0] / det};
  return c;
}

void split_periodic(const Cell& cell, double x0, double y0, double lx, double ly,
                    std::vector<std::array<double, 4>>& pieces) {
  // work in fractional coordinates, where the cell faces are the integer lines
  auto s = cell.to_frac(x0, y0);
  auto ds = cell.to_frac(lx, ly);
  double cuts[16];
  int n = 0;
  cuts[n++] = 0.0;
  for (int k = 0; k < 2; ++k) {
    if (ds[k] == 0.0) continue;
    const double lo = std::min(s[k], s[k] + ds[k]), hi = std::max(s[k], s[k] + ds[k]);
    // a branch vector is shorter than a cell, so a few crossings at most
    for (double face = std::floor(lo) + 1.0; face < hi && n < 14; face += 1.0)
      cuts[n++] = (face - s[k]) / ds[k];
  }
  cuts[n++] = 1.0;
  std::sort(cuts, cuts + n);
  for (int k = 0; k + 1 < n; ++k) {
    const double t0 = cuts[k], t1 = cuts[k + 1];
    if (t1 - t0 < 1e-12) continue;
    // the piece's midpoint says which image of the cell it lies in
    const double tm = 0.5 * (t0 + t1);
    const double n0 = std::floor(s[0] + tm * ds[0]), n1 = std::floor(s[1] + tm * ds[1]);
    const auto shift = cell.to_world(n0, n1);
    pieces.push_back({x0 + t0 * lx - shift[0], y0 + t0 * ly - shift[1],
                      x0 + t1 * lx - shift[0], y0 + t1 * ly - shift[1]});
  }
}

void straddle_images(const Cell& cell, double x, double y, double radius,
                     std::vector<std::array<int, 2>>& shifts) {
  auto s = cell.to_frac(x, y);
  // a disk's half-extent along fractional axis k is radius * |row k of h_inv|
  const double e0 = radius * std::hypot(cell.h_inv[0], cell.h_inv[1]);
  const double e1 = radius * std::hypot(cell.h_inv[2], cell.h_inv[3]);
  int o0[2] = {0, 0}, o1[2] = {0, 0};
  int m0 = 1, m1 = 1;
  if (s[0] - e0 < 0.0) o0[m0++] = 1;       // pokes out the left face: copy one cell right
  else if (s[0] + e0 > 1.0) o0[m0++] = -1;
  if (s[1] - e1 < 0.0) o1[m1++] = 1;
  else if (s[1] + e1 > 1.0) o1[m1++] = -1;
  for (int i = 0; i < m0; ++i)
    for (int j = 0; j < m1; ++j)
      if (i != 0 || j != 0) shifts.push_back({o0[i], o1[j]});
}

}  // namespace ovallab::render::detail
