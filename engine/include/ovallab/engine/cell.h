// The periodic cell: a general 2x2 matrix H whose columns span the cell (biaxial tests keep
// it diagonal; simple shear can come later). Positions are fractional, x = H s, so the
// minimum image is a rounding and an affine deformation moves every grain for free.
#pragma once

#include <Eigen/Dense>

namespace ovallab {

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
};

}  // namespace ovallab
