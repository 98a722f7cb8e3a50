#include "ovallab/protocol/stages/cyclic_shear.h"

#include <cmath>
#include <sstream>

#include "ovallab/engine/error.h"
#include "ovallab/protocol/stage_keys.h"

namespace ovallab {

void CyclicShearStage::keys(schema::KindKeys<CyclicShearStage>& k) {
  using Y = CyclicShearStage;
  k.number("friction", &Y::friction, 0.0, 10.0, "", "Coulomb friction while shearing");
  k.number("strain_increment", &Y::strain_increment, 1e-10, 1e-3, "", "axial (y) strain per step");
  k.number("lateral_stress_Pa", &Y::lateral_stress_Pa, 1.0, 1e9, "Pa", "sxx held by the servo");
  k.number("amplitude", &Y::amplitude, 1e-6, 0.5, "", "reversal at eps_1 = +-amplitude (a stress ratio: stress_cycles)");
  k.integer("cycles", &Y::cycles, 1, 100000, "loading then unloading, each");
  k.number("max_strain_increment", &Y::max_strain_increment, 1e-9, 1e-3, "", "servo cap on x");
  k.number("servo_gain", &Y::servo_gain, 1e-3, 1.0, "", "beta of the x servo");
}

std::string CyclicShearStage::check_state(const ProtocolCommon& c, const State&) const {
  return cycle_past_the_last(c, cycles);
}

std::string CyclicShearStage::describe(const std::string& name) const {
  std::ostringstream o;
  o << name << ": friction " << friction << ", d eps_1 = " << strain_increment << " per step, sxx = "
    << lateral_stress_Pa / 1e3 << " kPa, " << cycles << " cycles, reversal at |eps_1| = " << amplitude;
  return o.str();
}

std::int64_t CyclicShearStage::estimated_steps() const {
  return cyclic_steps(amplitude, cycles, strain_increment);
}

// sxx held: p = sxx / (1 - q/p) at the peak, taken at q/p = 0.7 (granular materials with
// friction 0.5 peak near 0.6-0.7)
double CyclicShearStage::peak_mean_stress_Pa() const { return lateral_stress_Pa / (1.0 - 0.7); }

std::int64_t CyclicShearStage::half_cycle_steps() const { return static_cast<std::int64_t>(2 * amplitude / strain_increment); }

std::vector<StagePlot> CyclicShearStage::plots(const ProtocolCommon&, const State&) const {
  // the paper's Figs. 2-5
  return {{"", "eps_1", "q_over_p"}, {"", "gamma", "q_over_p"}, {"", "eps_v", "q_over_p"}, {"", "eps_1", "Z"}};
}

void CyclicShearStage::apply(StageRun& run, State&) const {
  // friction on, x held at the lateral stress, y strained in the current phase's sense
  run.set_damping();
  run.sim.set_friction(friction);
  BoundaryControl bc;
  bc.x = AxisControl::stress(lateral_stress_Pa, max_strain_increment, servo_gain);
  bc.y = AxisControl::strain(run.common.phase == 0 ? strain_increment : -strain_increment);
  run.sim.set_control(bc);
}

void CyclicShearStage::check(StageRun& run, State&) const {
  // only the cheap measures here: this runs every step
  const double e1 = run.eps_1();
  const bool reverse = run.common.phase == 0 ? e1 >= amplitude : e1 <= -amplitude;
  if (!reverse || run.reverse(cycles)) return;
  BoundaryControl bc = run.sim.control();
  bc.y = AxisControl::strain(run.common.phase == 0 ? strain_increment : -strain_increment);
  run.sim.set_control(bc);
}

}  // namespace ovallab
