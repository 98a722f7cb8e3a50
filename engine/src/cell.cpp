#include "ovallab/engine/cell.h"

namespace ovallab {

void PeriodicCell::set(const Eigen::Matrix2d& h) {
  H = h;
  H_inv = h.inverse();
}

}  // namespace ovallab
