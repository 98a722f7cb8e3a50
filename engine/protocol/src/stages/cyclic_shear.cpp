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
  k.number("amplitude", &Y::amplitude, 0.0, 0.5, "", "reversal at eps_1 = +-amplitude, or");
  k.number("q_over_p_limit", &Y::q_over_p_limit, 0.0, 0.99, "", "reversal at q/p = +-limit (exactly one of the two)");
  k.integer("cycles", &Y::cycles, 1, 100000, "loading then unloading, each");
  k.number("max_strain_increment", &Y::max_strain_increment, 1e-9, 1e-3, "", "servo cap on x");
  k.number("servo_gain", &Y::servo_gain, 1e-3, 1.0, "", "beta of the x servo");
}

std::string CyclicShearStage::check_state(const ProtocolCommon& c, const State&) const {
  if (c.cycle >= cycles) return "cycle " + std::to_string(c.cycle + 1) + " of " + std::to_string(cycles);
  return {};
}

std::string CyclicShearStage::describe(const std::string& name) const {
  std::ostringstream o;
  o << name << ": friction " << friction << ", d eps_1 = " << strain_increment << " per step, sxx = "
    << lateral_stress_Pa / 1e3 << " kPa, " << cycles << " cycles, reversal at "
    << (amplitude > 0 ? "|eps_1| = " + std::to_string(amplitude) : "|q/p| = " + std::to_string(q_over_p_limit));
  return o.str();
}

// a first loading 0 -> +A, then 2A per half cycle: A (4 cycles - 1) / increment
std::int64_t CyclicShearStage::estimated_steps() const {
  if (!(amplitude > 0)) return -1;
  return static_cast<std::int64_t>(std::llround(amplitude * (4.0 * cycles - 1.0) / strain_increment));
}

// sxx held: p = sxx / (1 - q/p) at the peak, taken at q/p = 0.7 (granular materials with
// friction 0.5 peak near 0.6-0.7)
double CyclicShearStage::peak_mean_stress_Pa() const { return lateral_stress_Pa / (1.0 - 0.7); }

std::int64_t CyclicShearStage::half_cycle_steps() const {
  return amplitude > 0 ? static_cast<std::int64_t>(2 * amplitude / strain_increment) : 0;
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
  const Eigen::Matrix2d& sigma = run.sim.stress().sigma;
  const double p = mean_stress_p(sigma);
  const double q_over_p = p > 0 ? deviator_q(sigma) / p : 0.0;
  const double e1 = run.eps_1();
  const bool loading = run.common.phase == 0;
  bool reverse;
  if (amplitude > 0) reverse = loading ? e1 >= amplitude : e1 <= -amplitude;
  else reverse = loading ? q_over_p >= q_over_p_limit : q_over_p <= -q_over_p_limit;
  if (!reverse && std::fabs(e1) > 0.5) {
    std::ostringstream m;
    m << "cyclic shear: q/p = " << q_over_p << " never reached the reversal limit " << q_over_p_limit
      << " within 50% axial strain; lower q_over_p_limit or use amplitude";
    throw Error(m.str());
  }
  if (!reverse || run.reverse(cycles)) return;
  BoundaryControl bc = run.sim.control();
  bc.y = AxisControl::strain(run.common.phase == 0 ? strain_increment : -strain_increment);
  run.sim.set_control(bc);
}

}  // namespace ovallab
