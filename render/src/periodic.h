// Periodic-cell geometry on the CPU: fractional coordinates, chains split at the boundary,
// the images of grains that straddle it.
#pragma once

#include <array>
#include <vector>

namespace ovallab::render::detail {

// cell matrix h = [h0 h1] (columns) and its inverse, row-major h_inv
struct Cell {
  std::array<double, 4> h{1, 0, 0, 1};      // h0 = (h[0], h[1]), h1 = (h[2], h[3])
  std::array<double, 4> h_inv{1, 0, 0, 1};  // s = h_inv * x, rows (h_inv[0], h_inv[1]), ...
  std::array<double, 2> to_frac(double x, double y) const {
    return {h_inv[0] * x + h_inv[1] * y, h_inv[2] * x + h_inv[3] * y};
  }
  std::array<double, 2> to_world(double s0, double s1) const {
    return {h[0] * s0 + h[2] * s1, h[1] * s0 + h[3] * s1};
  }
};

// throws std::runtime_error for a degenerate cell
Cell make_cell(const double cell[4]);

// a segment (x0, y0) -> (x0 + lx, y0 + ly) cut where it crosses the cell's faces, each piece
// shifted back by whole cell vectors into the cell; pieces appended as {x0, y0, x1, y1}
void split_periodic(const Cell& cell, double x0, double y0, double lx, double ly,
                    std::vector<std::array<double, 4>>& pieces);

// the image shifts (n0, n1), besides (0, 0), at which a disk of the given radius centred at
// (x, y) inside the cell also reaches into the cell; appended to shifts
void straddle_images(const Cell& cell, double x, double y, double radius,
                     std::vector<std::array<int, 2>>& shifts);


}  // namespace ovallab::render::detail
