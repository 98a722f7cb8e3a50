// The paper's protocol as a state machine over the engine: isotropic compression in stages
// to equilibrium, then cyclic biaxial shear with reversals. The CLI, the GUI and the tests
// advance it one step at a time.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "ovallab/protocol/scene.h"
#include "ovallab/protocol/series.h"

namespace ovallab {

struct ProtocolState {
  std::int32_t stage = 0;     // index into scene.stages
  std::int32_t level = 0;     // compression: index into pressures_Pa
  std::int32_t cycle = 0;     // cyclic shear: completed cycles
  std::int32_t phase = 0;     // cyclic shear: 0 loading, 1 unloading
  std::int32_t started = 0;   // the stage's settings are applied
  std::int32_t done = 0;
  std::int64_t level_start_step = 0;
  double eps0_xx = 0, eps0_yy = 0;  // cell strains at the start of the stage
  // preparation to a target void ratio: trial number, friction of this trial, bracket
  std::int32_t trial = 0;
  std::int32_t last_moved = 0;  // the bracket end moved last (-1 low, 1 high); it also fills the
                                // padding, so raw-byte checkpoints are deterministic
  double trial_friction = 0;
  double mu_lo = 0, e_lo = 0, mu_hi = 0, e_hi = 0;  // e > 0: that end of the bracket is known
  double slope = 0;  // de/dmu learnt from two trials below the target (0: not yet)
};
// checkpoints write it as raw bytes: no padding allowed
static_assert(sizeof(ProtocolState) == 6 * 4 + 8 + 2 * 8 + 2 * 4 + 6 * 8);

// What a step belonged to: the stage, phase and cycle it ran in (a reversal or a stage end at
// that step switches the protocol only after it), and the strains that stage counts from.
// Rows, snapshots and frames of the step are labelled with it.
struct StepLabels {
  int stage = 0;
  std::string stage_label, phase;
  int cycle = 0;
  double eps0_xx = 0, eps0_yy = 0;
};

struct ProtocolEvent {
  // Restart: a target-void-ratio trial starts again from the last state before the first
  // contact (Protocol::restart_step); what was recorded after it belongs to a discarded trial
  enum class Kind { StageStart, LevelReached, Reversal, CycleEnd, StageEnd, Done, Restart };
  Kind kind;
  std::string text;
};

// The states a target-void-ratio trial restarts from (none outside such a stage)
struct RestartPoints {
  std::optional<Simulation::Snapshot> before_contact;  // the last state before the first contact
  std::optional<Simulation::Snapshot> before_network;  // a late gas state of the first trial
};

class Protocol {
 public:
  // sim must be in its initial state (target void ratio trials restart from it)
  Protocol(const Scene& scene, Simulation& sim)
      : scene_(scene), sim_(sim), initial_(sim.save()), labels_(current_labels()) {}

  // one engine step, then the protocol's checks; events are appended
  void step(std::vector<ProtocolEvent>& events);
  bool done() const { return state_.done != 0; }

  const ProtocolState& state() const { return state_; }
  // restores a checkpointed state and re-applies its stage's friction and boundary control
  void resume(const ProtocolState& s, RestartPoints restart = {});
  const RestartPoints& restart_points() const { return restart_; }
  // the step a preparation trial restarted from at the last Restart event (rows up to it stay)
  std::int64_t restart_step() const { return restart_step_; }
  const Stage* stage() const;
  std::string stage_label() const;   // e.g. "compression 25 kPa", "cyclic shear"
  std::string phase_label() const;   // "loading", "unloading" or ""
  // the cycle shown to users: from 1 while shearing, the last one after the protocol ends,
  // 0 outside the cyclic stages
  int cycle_number() const;
  // the labels of the step just taken (before any step: of the state as it is)
  const StepLabels& step_labels() const { return labels_; }

  // strains of the current stage (compression positive): eps_1 axial (y), eps_2 lateral (x)
  double eps_1() const { return sim_.strains().eps_yy - state_.eps0_yy; }
  double eps_2() const { return sim_.strains().eps_xx - state_.eps0_xx; }

  // the measures of the current state, labelled with the step that led to it
  SeriesRow measure() const;

 private:
  void begin_stage(std::vector<ProtocolEvent>& events);
  void apply_compression_level();
  void apply_stage_settings();  // friction and boundary control of the current stage and phase
  // one handler per stage kind: its settings, and its checks after each step
  void apply(const CompressionStage& c);
  void apply(const CyclicShearStage& c);
  void check(const CompressionStage& c, std::vector<ProtocolEvent>& events);
  void check(const CyclicShearStage& c, std::vector<ProtocolEvent>& events);
  void end_stage(std::vector<ProtocolEvent>& events);
  // after the last pressure of a stage with a target void ratio: accept, or start a trial
  bool next_trial(std::vector<ProtocolEvent>& events);
  std::string summary() const;
  StepLabels current_labels() const;

  const Scene& scene_;
  Simulation& sim_;
  ProtocolState state_;
  Simulation::Snapshot initial_;
  RestartPoints restart_;
  bool gas_ = false;                                    // the servo runs at the gas cap
  bool gas_now() const;                                 // the state is a gas (stress < 1 % of the target)
  std::int64_t restart_step_ = 0;
  StepLabels labels_;
};

}  // namespace ovallab
