// Stress-controlled drained cycles: sxx held by its servo, syy by a servo whose target moves
// by stress_increment_Pa per step between two turning stresses, given as syy_max_Pa and
// syy_min_Pa or as q = +-csr p (with sxx held, q/p = csr is syy = sxx (1 + csr) / (1 - csr)).
// A half cycle ends when the target has reached its turning stress and both measured stresses
// are within stress_tolerance of their targets. This is the one way to reverse at a stress
// ratio: it replaces cyclic_shear's q_over_p_limit (the same turning points, there reached
// under strain control and overshot by up to one step's stress).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "ovallab/protocol/stage_kind.h"

namespace ovallab {

struct StressCyclesStage : StageKindDefaults {
  static constexpr const char* kType = "stress_cycles";
  static constexpr const char* kDefaultName = "stress-controlled cycles";
  static constexpr StageTraits kTraits{.cyclic = true, .preparation = false, .paper_figures = false, .needs_packing = true};

  double friction = 0.5;
  double lateral_stress_Pa = 1e5;   // sxx held by the servo
  double stress_increment_Pa = 10;  // the syy target's step per step
  double csr = 0.3;                 // turning at q/p = +-csr, or
  double syy_max_Pa = 0.0, syy_min_Pa = 0.0;  // between these
  int cycles = 2;
  double stress_tolerance = 0.005;  // relative error of sxx and syy at a turning point
  double max_strain_increment = 2e-5;  // the servos' cap per step
  double servo_gain = 0.2;
  double max_axial_strain = 0.1;    // |eps_1| of a half cycle that has not turned: the stress is beyond the packing's strength

  struct State {
    double target_Pa = 0;  // the syy target now
    template <class S, class F> static void fields(S& s, F&& f) { f(s.target_Pa); }
  };

  static void keys(schema::KindKeys<StressCyclesStage>& k);
  template <class Has> std::string validate(const Has& has, int) {
    // turning stresses without a CSR replace the default CSR
    if ((has("syy_max_Pa") || has("syy_min_Pa")) && !has("csr")) csr = 0.0;
    const bool stresses = syy_max_Pa > 0 || syy_min_Pa > 0;
    if ((csr > 0) == stresses) return "needs exactly one pair of turning points: csr (q/p = +-csr) or syy_max_Pa and syy_min_Pa";
    if (stresses && !(syy_min_Pa > 0 && syy_min_Pa < syy_max_Pa))
      return "needs 0 < syy_min_Pa < syy_max_Pa (got " + std::to_string(syy_min_Pa) + " and " + std::to_string(syy_max_Pa) + ")";
    return {};
  }
  std::vector<std::pair<std::string, std::string>> alternatives() const { return {{"csr", "syy_max_Pa"}, {"csr", "syy_min_Pa"}}; }
  std::string check_state(const ProtocolCommon& c, const State&) const;
  std::string describe(const std::string& name) const;
  double peak_mean_stress_Pa() const { return 0.5 * (lateral_stress_Pa + turning_Pa(0)); }
  std::vector<std::string> live_keys() const { return {"lateral_stress_Pa", "stress_increment_Pa"}; }
  std::vector<StagePlot> plots(const ProtocolCommon& c, const State&) const;

  // the syy a phase turns at
  double turning_Pa(int phase) const;
  void begin(StageRun& run, State& s) const;
  void apply(StageRun& run, State& s) const;
  void check(StageRun& run, State& s) const;
};

}  // namespace ovallab
