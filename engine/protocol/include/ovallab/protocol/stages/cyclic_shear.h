// Drained cyclic biaxial shear, strain controlled: y strained at a fixed increment per step,
// x held at the lateral stress by the servo, reversal at an axial strain amplitude; the paper's
// test. (A reversal at a stress ratio is the stress_cycles stage: the same turning points
// q = +-CSR p, reached under stress control; one way to ask for them.)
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
  double amplitude = 0.01;             // reversal at |eps_1| = amplitude
  int cycles = 2;
  double max_strain_increment = 2e-5;  // servo cap on x
  double servo_gain = 0.2;

  struct State {
    template <class S, class F> static void fields(S&, F&&) {}
  };

  static void keys(schema::KindKeys<CyclicShearStage>& k);
  std::string check_state(const ProtocolCommon& c, const State&) const;
  std::string describe(const std::string& name) const;
  std::int64_t estimated_steps() const;
  double peak_mean_stress_Pa() const;
  std::int64_t half_cycle_steps() const;
  std::vector<std::string> live_keys() const { return {"lateral_stress_Pa", "strain_increment", "amplitude"}; }
  // one way to reverse at a stress ratio: the stress-controlled stage
  std::vector<std::pair<std::string, std::string>> retired_keys() const {
    return {{"q_over_p_limit", "a reversal at q/p = +-limit is type = \"stress_cycles\" with csr = limit (the same turning "
                               "points, reached under stress control); cyclic_shear reverses at an axial strain amplitude"}};
  }
  std::vector<StagePlot> plots(const ProtocolCommon&, const State&) const;

  void apply(StageRun& run, State& s) const;
  void check(StageRun& run, State& s) const;
};

}  // namespace ovallab
