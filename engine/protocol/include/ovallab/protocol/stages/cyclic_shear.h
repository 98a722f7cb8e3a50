// Drained cyclic biaxial shear, strain controlled: y strained at a fixed increment per step,
// x held at the lateral stress by the servo, reversal at an axial strain amplitude or a stress
// ratio; the paper's test.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "ovallab/protocol/stage_kind.h"

namespace ovallab {

struct CyclicShearStage : StageKindDefaults {
  static constexpr const char* kType = "cyclic_shear";
  static constexpr const char* kDefaultName = "cyclic shear";
  static constexpr StageTraits kTraits{.cyclic = true, .preparation = false, .paper_figures = true};

  double friction = 0.5;
  double strain_increment = 2e-7;      // axial (y) strain per step, the paper's 0.00002 %
  double lateral_stress_Pa = 1e5;      // sxx held by the servo
  double amplitude = 0.01;             // reversal at |eps_1| = amplitude (0: use the q/p limit)
  double q_over_p_limit = 0.0;         // reversal at |q/p| = limit (0: use the amplitude)
  int cycles = 2;
  double max_strain_increment = 2e-5;  // servo cap on x
  double servo_gain = 0.2;

  struct State {
    template <class S, class F> static void fields(S&, F&&) {}
  };

  static void keys(schema::KindKeys<CyclicShearStage>& k);
  template <class Has> std::string validate(const Has& has, int) {
    // a q/p limit without an amplitude replaces the default amplitude
    if (has("q_over_p_limit") && !has("amplitude")) amplitude = 0.0;
    if ((amplitude > 0) == (q_over_p_limit > 0))
      return "needs exactly one reversal rule: amplitude (axial strain) or q_over_p_limit (stress ratio)";
    return {};
  }
  std::string check_state(const ProtocolCommon& c, const State&) const;
  std::string describe(const std::string& name) const;
  std::int64_t estimated_steps() const;
  double peak_mean_stress_Pa() const;
  std::int64_t half_cycle_steps() const;
  std::vector<std::pair<std::string, std::string>> alternatives() const { return {{"amplitude", "q_over_p_limit"}}; }
  std::vector<std::string> live_keys() const { return {"lateral_stress_Pa", "strain_increment", "amplitude"}; }

  void apply(StageRun& run, State& s) const;
  void check(StageRun& run, State& s) const;
};

}  // namespace ovallab
