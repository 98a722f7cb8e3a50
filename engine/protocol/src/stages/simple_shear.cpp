#include "ovallab/protocol/stages/simple_shear.h"

#include <cmath>
#include <sstream>

#include "ovallab/engine/error.h"
#include "ovallab/protocol/stage_keys.h"

namespace ovallab {

void SimpleShearStage::keys(schema::KindKeys<SimpleShearStage>& k) {
  using S = SimpleShearStage;
  k.number("friction", &S::friction, 0.0, 10.0, "", "Coulomb friction while shearing");
  k.number("shear_increment", &S::shear_increment, 1e-10, 1e-3, "",
           "gamma_xy per step (compression positive: loading moves the top of the cell along -x)");
  k.number("gamma_amplitude", &S::gamma_amplitude, 1e-6, 0.5, "",
           "reversal at gamma_xy = +-amplitude; the tilt must stay within half the cell's width");
  k.number("normal_stress_Pa", &S::normal_stress_Pa, 1.0, 1e9, "Pa", "syy held by the servo");
  k.integer("cycles", &S::cycles, 1, 100000, "loading then unloading, each");
  k.number("max_strain_increment", &S::max_strain_increment, 1e-9, 1e-3, "", "servo cap on y");
  k.number("servo_gain", &S::servo_gain, 1e-3, 1.0, "", "beta of the y servo");
}

std::string SimpleShearStage::check_state(const ProtocolCommon& c, const State&) const {
  return cycle_past_the_last(c, cycles);
}

std::string SimpleShearStage::describe(const std::string& name) const {
  std::ostringstream o;
  o << name << ": gamma_xy += " << shear_increment << " per step between +-" << gamma_amplitude << ", eps_xx = 0, syy = "
    << normal_stress_Pa / 1e3 << " kPa held, " << cycles << " cycles, friction " << friction;
  return o.str();
}

std::int64_t SimpleShearStage::estimated_steps() const {
  return cyclic_steps(gamma_amplitude, cycles, shear_increment);
}

std::vector<StagePlot> SimpleShearStage::plots(const ProtocolCommon&, const State&) const {
  return {{"stress-strain", "gamma_xy", "tau_ratio"},
          {"stress path", "p_kPa", "sxy_kPa"},
          {"principal stress axis", "gamma_xy", "stress_axis_deg"},
          {"volumetric", "gamma_xy", "eps_v"}};
}

void SimpleShearStage::apply(StageRun& run, State&) const {
  // the tilt the amplitude reaches, against half the width: beyond it the minimum image of a
  // skewed cell is another lattice vector (LAMMPS flips the box there)
  const Eigen::Matrix2d& H0 = run.common.cell0();
  const double reach = std::fabs(H0(0, 1)) + gamma_amplitude * H0(1, 1), half = 0.5 * H0(0, 0);
  if (reach > half) {
    std::ostringstream m;
    m << "simple_shear: gamma_amplitude = " << gamma_amplitude << " would tilt the cell by " << reach
      << " m, beyond half its width (" << half << " m), where it would have to be flipped to its other periodic image; "
      << "lower gamma_amplitude to at most " << (half - std::fabs(H0(0, 1))) / H0(1, 1) << ", or use a cell wider than tall";
    throw Error(m.str());
  }
  run.set_damping();
  run.sim.set_friction(friction);
  BoundaryControl bc;
  bc.x = AxisControl::strain(0.0);
  bc.y = AxisControl::stress(normal_stress_Pa, max_strain_increment, servo_gain);
  // loading drives gamma_xy (compression positive) up: the top of the cell along -x
  bc.shear_increment = run.common.phase == 0 ? -shear_increment : shear_increment;
  run.sim.set_control(bc);
}

void SimpleShearStage::check(StageRun& run, State&) const {
  const double g = run.gamma_xy();
  const bool reverse = run.common.phase == 0 ? g >= gamma_amplitude : g <= -gamma_amplitude;
  if (!reverse || run.reverse(cycles)) return;
  BoundaryControl bc = run.sim.control();
  bc.shear_increment = run.common.phase == 0 ? -shear_increment : shear_increment;
  run.sim.set_control(bc);
}

}  // namespace ovallab
