// Isotropic compression in stages to equilibrium, optionally to a target void ratio by a
// preparation friction found in trials (each restarting from an earlier state).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "ovallab/protocol/stage_kind.h"

namespace ovallab {

struct CompressionStage : StageKindDefaults {
  static constexpr const char* kType = "compression";  // in scene files
  static constexpr const char* kDefaultName = "compression";
  static constexpr StageTraits kTraits{.cyclic = false, .preparation = true, .paper_figures = false};

  std::vector<double> pressures_Pa{15e3, 25e3, 50e3, 100e3};  // isotropic targets, in turn
  double friction = 0.0;               // frictionless preparation, as in the paper
  double stress_tolerance = 0.01;      // relative error of sxx and syy at equilibrium
  double unbalanced_tolerance = 0.01;  // unbalanced-force ratio at equilibrium
  // "each": equilibrium (stress and unbalanced force) at every pressure; "last": the earlier
  // pressures need only their stress, equilibrium is waited for at the last one
  std::string equilibrium = "each";
  double max_strain_increment = 2e-5;  // servo cap (per step)
  // the cap in a gas of grains (fewer contacts than one per grain, or a stress below 1 % of
  // the target), far from jamming (0: the same cap)
  double gas_strain_increment = 0.0;
  double gas_damping_coefficient = -1.0;  // the damping coefficient in a gas (< 0: the stage's)
  double servo_gain = 0.2;
  std::int64_t max_steps = 2000000;    // per pressure; reaching it is an error
  // preparation to a target void ratio at the last pressure (0: off), first stage only: the
  // compression is repeated from the initial sample with a preparation friction found by
  // secant steps in [0, max_preparation_friction] (friction makes looser packings); a target
  // outside [e(0), e(max)] stops the run with the reachable range
  double target_void_ratio = 0.0;
  double void_ratio_tolerance = 5e-4;
  double max_preparation_friction = 0.5;
  int max_trials = 10;
  // where a trial restarts: "first_contact", the last state before any contact (the bits of a
  // run from the initial sample), or "network", the last gas state before the contact network
  // forms (the last gas state, saved every 500 steps; its collisions had the first trial's friction)
  std::string restart = "first_contact";
  // a target out of reach: "stop" the run with the reachable range, or take the "closest"
  // packing (the frictionless one when even it is looser: disks at the ovals' void ratio)
  std::string unreachable = "stop";

  struct State {
    std::int32_t level = 0;  // index into pressures_Pa
    std::int64_t level_start_step = 0;
    // preparation to a target void ratio: trial number, friction of this trial, bracket
    std::int32_t trial = 0;
    std::int32_t last_moved = 0;  // the bracket end moved last (-1 low, 1 high)
    double trial_friction = 0;
    double mu_lo = 0, e_lo = 0, mu_hi = 0, e_hi = 0;  // e > 0: that end of the bracket is known
    double slope = 0;  // de/dmu learnt from two trials below the target (0: not yet)
    // the trials so far: their preparation friction and the void ratio they reached (the
    // first kMarked, for the plots)
    static constexpr int kMarked = 16;
    double trial_mu[kMarked] = {}, trial_e[kMarked] = {};
    bool gas = false;  // the servo runs at the gas cap (derived from the state, not checkpointed)
    template <class S, class F> static void fields(S& s, F&& f) {
      f(s.level), f(s.level_start_step), f(s.trial), f(s.last_moved), f(s.trial_friction);
      f(s.mu_lo), f(s.e_lo), f(s.mu_hi), f(s.e_hi), f(s.slope), f(s.trial_mu), f(s.trial_e);
    }
  };

  static void keys(schema::KindKeys<CompressionStage>& k);
  template <class Has> std::string validate(const Has&, int index) {
    if (target_void_ratio > 0 && index != 0)
      return "target_void_ratio is only possible in the first stage (it restarts from the initial sample)";
    return {};
  }
  std::string label(const std::string& name, const ProtocolCommon&, const State& s) const;
  std::string check_state(const ProtocolCommon&, const State& s) const;
  std::string describe(const std::string& name) const;
  double peak_mean_stress_Pa() const;
  double prepared_stress_Pa() const { return pressures_Pa.back(); }
  void estimate_preparation(StageEstimate& e) const;
  std::vector<StagePlot> plots(const ProtocolCommon&, const State& s) const;

  void begin(StageRun& run, State& s) const;
  // friction, damping and the servo of the state as it is (a resumed or restarted state too)
  void apply(StageRun& run, State& s) const;
  void check(StageRun& run, State& s) const;

 private:
  double level_pressure(const State& s) const;
  bool gas_now(const StageRun& run, const State& s) const;
  void apply_level(StageRun& run, const State& s) const;  // the servo to the level's pressure
  // after the last pressure of a stage with a target void ratio: accept, or start a trial
  bool next_trial(StageRun& run, State& s) const;
};

}  // namespace ovallab
