#include "ovallab/protocol/stages/stress_cycles.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "ovallab/engine/error.h"
#include "ovallab/protocol/stage_keys.h"

namespace ovallab {

void StressCyclesStage::keys(schema::KindKeys<StressCyclesStage>& k) {
  using C = StressCyclesStage;
  k.number("friction", &C::friction, 0.0, 10.0, "", "Coulomb friction while shearing");
  k.number("lateral_stress_Pa", &C::lateral_stress_Pa, 1.0, 1e9, "Pa", "sxx held by the servo");
  k.number("stress_increment_Pa", &C::stress_increment_Pa, 1e-6, 1e9, "Pa", "the syy target's step per step");
  k.number("csr", &C::csr, 0.0, 0.99, "", "turning at q/p = +-csr (sxx held: syy = sxx (1 +- csr) / (1 -+ csr)), or");
  k.number("syy_max_Pa", &C::syy_max_Pa, 0.0, 1e9, "Pa", "turning at these syy (exactly one of csr and the pair)");
  k.number("syy_min_Pa", &C::syy_min_Pa, 0.0, 1e9, "Pa", "the lower turning syy");
  k.integer("cycles", &C::cycles, 1, 100000, "loading then unloading, each");
  k.number("stress_tolerance", &C::stress_tolerance, 1e-6, 0.2, "", "a turning point: relative error of sxx and syy");
  k.number("max_strain_increment", &C::max_strain_increment, 1e-9, 1e-3, "", "the servos' cap per step");
  k.number("servo_gain", &C::servo_gain, 1e-3, 1.0, "", "beta of the servos");
  k.number("max_axial_strain", &C::max_axial_strain, 1e-3, 0.5, "",
           "|eps_1| of a half cycle that has not turned: the turning stress is beyond the packing's strength");
}

double StressCyclesStage::turning_Pa(int phase) const {
  if (csr > 0) return phase == 0 ? lateral_stress_Pa * (1 + csr) / (1 - csr) : lateral_stress_Pa * (1 - csr) / (1 + csr);
  return phase == 0 ? syy_max_Pa : syy_min_Pa;
}

std::string StressCyclesStage::check_state(const ProtocolCommon& c, const State& s) const {
  if (std::string past = cycle_past_the_last(c, cycles); !past.empty()) return past;
  if (!(s.target_Pa >= 0)) return "a negative stress target";
  return {};
}

std::string StressCyclesStage::describe(const std::string& name) const {
  std::ostringstream o;
  o << name << ": drained, sxx = " << lateral_stress_Pa / 1e3 << " kPa held, syy target stepping " << stress_increment_Pa
    << " Pa per step between " << turning_Pa(1) / 1e3 << " and " << turning_Pa(0) / 1e3 << " kPa";
  if (csr > 0) o << " (q/p = +-" << csr << ")";
  o << ", " << cycles << " cycles, friction " << friction;
  return o.str();
}

std::vector<StagePlot> StressCyclesStage::plots(const ProtocolCommon&, const State&) const {
  const double s2 = lateral_stress_Pa / 1e3, hi = turning_Pa(0) / 1e3, lo = turning_Pa(1) / 1e3;
  StagePlot path{"stress path", "p_kPa", "q_kPa"};
  path.levels = {{0.5 * (hi - s2), false, "turning q"}, {0.5 * (lo - s2), false, "turning q"}};
  StagePlot ratio{"stress ratio", "eps_1", "q_over_p"};
  if (csr > 0) ratio.levels = {{csr, false, "+csr"}, {-csr, false, "-csr"}};
  return {path, ratio, {"volumetric", "eps_1", "eps_v"}, {"axial strain", "cycles", "eps_1"}};
}

void StressCyclesStage::begin(StageRun& run, State& s) const { s.target_Pa = run.sim.stress().sigma(1, 1); }

void StressCyclesStage::apply(StageRun& run, State& s) const {
  run.set_damping();
  run.sim.set_friction(friction);
  BoundaryControl bc;
  bc.x = AxisControl::stress(lateral_stress_Pa, max_strain_increment, servo_gain);
  bc.y = AxisControl::stress(s.target_Pa, max_strain_increment, servo_gain);
  run.sim.set_control(bc);
}

void StressCyclesStage::check(StageRun& run, State& s) const {
  const Eigen::Matrix2d& sigma = run.sim.stress().sigma;
  const int phase = run.common.phase;
  const double turn = turning_Pa(phase);
  // the target moves towards the turning stress, then waits there
  s.target_Pa = phase == 0 ? std::min(turn, s.target_Pa + stress_increment_Pa) : std::max(turn, s.target_Pa - stress_increment_Pa);
  BoundaryControl bc = run.sim.control();
  bc.y.target_stress_Pa = s.target_Pa;
  run.sim.set_control(bc);
  const double e1 = run.eps_1();
  const bool turned = s.target_Pa == turn && std::fabs(sigma(1, 1) / turn - 1) < stress_tolerance &&
                      std::fabs(sigma(0, 0) / lateral_stress_Pa - 1) < stress_tolerance;
  if (!turned && std::fabs(e1) > max_axial_strain) {
    const double p = mean_stress_p(sigma);
    std::ostringstream m;
    m << "stress_cycles: syy never reached " << turn / 1e3 << " kPa (q/p = " << (turn - lateral_stress_Pa) / (turn + lateral_stress_Pa)
      << ") within |eps_1| = " << max_axial_strain << ": the packing holds q/p up to about "
      << (p > 0 ? deviator_q(sigma) / p : 0.0) << " here; lower csr (or the turning stresses), or raise max_axial_strain";
    throw Error(m.str());
  }
  if (turned) run.reverse(cycles);
}

}  // namespace ovallab
