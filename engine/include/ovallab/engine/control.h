// Boundary control of the periodic cell, one mode per axis: a prescribed strain increment
// per step, or a stress target held by a servo.
#pragma once

namespace ovallab {

struct AxisControl {
  enum class Mode { StrainRate, Stress };
  Mode mode = Mode::StrainRate;
  double strain_increment = 0.0;      // per step, compression positive (StrainRate)
  double target_stress_Pa = 0.0;      // compression positive (Stress)
  double max_strain_increment = 1e-5; // cap on the servo's step (per step)
  // fraction of the stress error the servo closes per step, through the cell's current
  // contact stiffness: d_eps = beta (sigma_target - sigma) / K, i.e. G = beta / (K dt)
  double servo_gain = 0.2;

  static AxisControl strain(double increment_per_step) {
    AxisControl c;
    c.strain_increment = increment_per_step;
    return c;
  }
  static AxisControl stress(double target_Pa, double max_increment, double gain = 0.2) {
    AxisControl c;
    c.mode = Mode::Stress;
    c.target_stress_Pa = target_Pa;
    c.max_strain_increment = max_increment;
    c.servo_gain = gain;
    return c;
  }
};

struct BoundaryControl {
  AxisControl x, y;
  // simple shear: the cell's off-diagonal term grows by shear_increment H_yy per step (the
  // top of the cell moves along +x), so the shear of the cell from a rectangular start,
  // gamma_xy = H_xy / H_yy0, grows by it; strain controlled only
  double shear_increment = 0.0;
};

// This step's strain increment of one axis (compression positive), from the measured stress
// and the contact stiffness of the cell along that axis, K = (1/V) sum kn (n_a l_a)^2 (Pa).
// With no contact the servo closes the cell at its cap, or at sparse_cap when that is larger
// (see Simulation::sparse_strain_increment).
double axis_strain_increment(const AxisControl& c, double stress_Pa, double stiffness_Pa, double sparse_cap = 0.0);

}  // namespace ovallab
