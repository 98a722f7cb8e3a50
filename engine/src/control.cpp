#include "ovallab/engine/control.h"

#include <algorithm>
#include <cmath>

namespace ovallab {

double axis_strain_increment(const AxisControl& c, double stress_Pa, double stiffness_Pa, double sparse_cap) {
  if (c.mode == AxisControl::Mode::StrainRate) return c.strain_increment;
  const double error = c.target_stress_Pa - stress_Pa;
  const double cap = c.max_strain_increment;
  // no contacts yet: close the gap at the capped rate, or as fast as no grain can feel it
  if (!(stiffness_Pa > 0.0)) {
    const double closing = std::max(cap, sparse_cap);
    return error > 0.0 ? closing : (error < 0.0 ? -cap : 0.0);
  }
  return std::clamp(c.servo_gain * error / stiffness_Pa, -cap, cap);
}

}  // namespace ovallab
