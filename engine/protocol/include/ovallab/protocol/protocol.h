// The protocol as a state machine over the engine: the scene's stages in turn (the paper's:
// isotropic compression in stages to equilibrium, then cyclic biaxial shear with reversals),
// each run by its kind (stage_kind.h, stages.h). The CLI, the GUI and the tests advance it one
// step at a time.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "ovallab/protocol/scene.h"
#include "ovallab/files/series.h"

namespace ovallab {

// The grains' orientations the series' rotation columns (rot_*) count from: taken before the
// first step of each half cycle of a cyclic stage (of each stage outside them), with the stage,
// cycle and phase they belong to. Checkpointed, so that a resumed run counts from the same
// angles (a reference of another stage, cycle or phase than the protocol's is taken again).
struct RotationReference {
  std::int32_t stage = -1, cycle = 0, phase = 0;
  std::vector<double> theta0;  // per grain (rad), as the engine accumulates theta
  // every checkpointed field once, for writing and reading
  template <class S, class F> static void fields(S& s, F&& f) { f(s.stage), f(s.cycle), f(s.phase), f(s.theta0); }
};

// The protocol's checkpointed state: where it is (ProtocolCommon), the current stage's own
// state, of its kind (stages.h), and the rotation columns' reference.
struct ProtocolState : ProtocolCommon {
  StageState kind;
  RotationReference rotation;
};

// What a step belonged to: the stage, phase and cycle it ran in (a reversal or a stage end at
// that step switches the protocol only after it), and the strains that stage counts from.
// Rows, snapshots and frames of the step are labelled with it.
struct StepLabels {
  int stage = 0;
  std::string stage_label, phase;
  int cycle = 0;
  double eps0_xx = 0, eps0_yy = 0;
  double p0_Pa = 0;
  Eigen::Matrix2d H0 = Eigen::Matrix2d::Identity();
  bool undrained = false;  // the stage's traits: du = p0 - p is reported
};

// The plots and results of stage `stage` of a scene from its series rows alone (a saved run):
// the kind's plots with a fresh state (no preparation trials marked) and p0 from the rows.
std::vector<StagePlot> stage_plots(const Scene& scene, int stage, const std::vector<SeriesRow>& stage_rows);
std::vector<std::pair<std::string, double>> stage_results(const Scene& scene, int stage, const std::vector<SeriesRow>& stage_rows);
// the rows of stage `stage`
std::vector<SeriesRow> rows_of_stage(const std::vector<SeriesRow>& rows, int stage);

class Protocol {
 public:
  // sim must be in its initial state (target void ratio trials restart from it)
  Protocol(const Scene& scene, Simulation& sim);

  // one engine step, then the protocol's checks; events are appended
  void step(std::vector<ProtocolEvent>& events);
  bool done() const { return state_.done != 0; }
  // the current stage's kind traits (of the last stage after the protocol ends)
  const StageTraits& traits() const;

  const ProtocolState& state() const { return state_; }
  // restores a checkpointed state and re-applies its stage's friction and boundary control;
  // `labels`: those of the step that led to the state (a moment kept in memory), else the
  // state's own
  void resume(const ProtocolState& s, RestartPoints restart = {}, const StepLabels* labels = nullptr);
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
  // the plots of the stage under way (of the last one after the protocol ends), from its state
  std::vector<StagePlot> plots() const;

 private:
  friend class StageRun;
  void begin_stage(std::vector<ProtocolEvent>& events);
  void end_stage(std::vector<ProtocolEvent>& events);
  // f(kind, state, run) with the current stage's kind and its state
  template <class F> void with_kind(std::vector<ProtocolEvent>& events, F&& f);
  std::string summary() const;
  StepLabels current_labels() const;
  // the rotation columns' reference angles, taken again when the half cycle (or stage) changed
  void refresh_rotation_reference();

  const Scene& scene_;
  Simulation& sim_;
  ProtocolState state_;
  Data initial_;
  RestartPoints restart_;
  std::int64_t restart_step_ = 0;
  StepLabels labels_;
};

}  // namespace ovallab
