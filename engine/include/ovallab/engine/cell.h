// The periodic cell: a general 2x2 matrix H whose columns span the cell (biaxial tests keep
// it diagonal; simple shear can come later). Positions are fractional, x = H s, so the
// minimum image is a rounding and an affine deformation moves every grain for free.
#pragma once

#include <Eigen/Dense>
#include <cmath>

namespace ovallab {

// a fractional coordinate wrapped into [0, 1): floor, with the round-off case s - floor(s) == 1
// folded back
inline double wrap_unit(double s) {
  const double w = s - std::floor(s);
  return w >= 1.0 ? 0.0 : w;
}
// the periodic image a fractional coordinate lies in, so that s = image_index(s) + wrap_unit(s)
inline long image_index(double s) {
  const double f = std::floor(s);
  return static_cast<long>(f) + (s - f >= 1.0 ? 1 : 0);
}

struct PeriodicCell {
  Eigen::Matrix2d H = Eigen::Matrix2d::Identity();     // (m)
  Eigen::Matrix2d H_inv = Eigen::Matrix2d::Identity();
  // velocity gradient of the last step, L = dH/dt H^-1 (1/s): the affine field is v = L x
  Eigen::Matrix2d L = Eigen::Matrix2d::Zero();
  double thickness_m = 1.0;

  void set(const Eigen::Matrix2d& h);
  double area() const { return H.determinant(); }
  // widths of the cell across each pair of opposite sides (m)
  double width_x() const { return area() / H.col(1).norm(); }
  double width_y() const { return area() / H.col(0).norm(); }
  bool is_diagonal() const { return H(0, 1) == 0.0 && H(1, 0) == 0.0; }
  // the world position of fractional (sx, sy) wrapped into the cell (m)
  Eigen::Vector2d wrapped_position(double sx, double sy) const {
    return H * Eigen::Vector2d(wrap_unit(sx), wrap_unit(sy));
  }
};

}  // namespace ovallab
