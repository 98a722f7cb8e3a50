// The stage-kind seam. A kind of protocol stage (a compression, cyclic shear, ...) is one
// struct in its own header and source under stages/, listed once in stages.h. It owns:
// - its parameters (the struct's members) and their scene keys (`keys`, through the schema),
//   with the checks between keys (`validate`);
// - its control law (`apply`: friction, damping and the boundary control) and what it checks
//   after each step (`check`: its levels, reversals and end);
// - its checkpointed state (`State`, whose fields it lists once in `State::fields`);
// - its labels and what it reports: traits, a description, plots, live keys, estimates.
// The protocol, the scene reader, the checkpoint and the apps ask the kind through these
// (std::visit over the variant of kinds), never by testing its name.
#pragma once

#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "ovallab/engine/simulation.h"
#include "ovallab/files/series.h"

namespace ovallab {

struct Scene;
namespace schema {
template <class Kind> class KindKeys;  // stage_keys.h
}

struct ProtocolEvent {
  // Restart: a target-void-ratio trial starts again from the last state before the first
  // contact (Protocol::restart_step); what was recorded after it belongs to a discarded trial
  // Reported: a state the stage reports (liquefaction): it has its series row and snapshot
  enum class Kind { StageStart, LevelReached, Reversal, CycleEnd, StageEnd, Done, Restart, Reported };
  Kind kind;
  std::string text;
};

// The states a target-void-ratio trial restarts from (none outside such a stage)
struct RestartPoints {
  std::optional<Data> before_contact;  // the last state before the first contact
  std::optional<Data> before_network;  // a late gas state of the first trial
};

// What the apps ask of a kind instead of its name.
struct StageTraits {
  // counts cycles, each a loading then an unloading (the phase and cycle labels, the
  // reversal rows that trade, compare and sweep read)
  bool cyclic = false;
  // prepares the sample: the test (what trade, compare, sweep and the figures read) is the
  // first stage after the preparations
  bool preparation = false;
  // its rows are the paper's Figs. 2-5 (q/p, Z and eps_v against eps_1)
  bool paper_figures = false;
  // holds the volume: the mean stress it loses is the equivalent pore pressure du = p0 - p
  // (series du_Pa, r_u = du / p0)
  bool undrained = false;
  // starts from a packing that carries stress (a constant volume's csr p0, the stress servos'
  // cycles about the stress held): a stage before it prepares one, or the sample is imported
  bool needs_packing = false;
};

// The protocol's own state, checkpointed: where it is, and what every stage counts from.
struct ProtocolCommon {
  std::int32_t stage = 0;    // index into scene.stages
  std::int32_t started = 0;  // the stage's settings are applied
  std::int32_t done = 0;
  std::int32_t cycle = 0;    // a cyclic stage: completed cycles
  std::int32_t phase = 0;    // a cyclic stage: 0 loading, 1 unloading
  double eps0_xx = 0, eps0_yy = 0;  // cell strains at the start of the stage
  std::int64_t start_step = 0;      // the step the stage began at (its settings applied)
  double p0_Pa = 0;                 // the mean stress at the start of the stage
  double H0[4] = {1, 0, 0, 1};      // the cell at the start of the stage (column-major)

  Eigen::Matrix2d cell0() const { return Eigen::Map<const Eigen::Matrix2d>(H0); }
  // every checkpointed field once, for writing and reading
  template <class S, class F> static void fields(S& s, F&& f) {
    f(s.stage), f(s.started), f(s.done), f(s.cycle), f(s.phase), f(s.eps0_xx), f(s.eps0_yy), f(s.start_step), f(s.p0_Pa), f(s.H0);
  }
};

// A plot a kind shows of its stage: live in the GUI and the frames, and its report figure.
// x and y name series columns or the quantities of plots.h ("cycles", "p_kPa", ...); levels
// and marks are in the plotted units.
struct PlotLevel {
  double value = 0;
  bool vertical = false;  // x = value (else y = value)
  std::string label;
};
struct PlotMarkAt {
  double x = 0, y = 0;
  std::string label;
};
struct StagePlot {
  std::string title;  // "" : "y against x"
  std::string x, y;
  std::vector<PlotLevel> levels = {};
  std::vector<PlotMarkAt> marks = {};
  bool log_x = false;
};

// What a preparation stage adds to a run's cost estimate (estimate.cpp)
struct StageEstimate {
  double e0 = 0;       // the void ratio the stage starts from
  bool disks = false;  // the sample is all disks
  double steps = 0, low = 0, high = 0;  // preparation steps: expected, and the range seen
  double trials = 1;   // expected preparation trials
};

// What a kind's handlers see of the protocol while its stage runs.
class Protocol;

class StageRun {
 public:
  StageRun(Protocol& protocol, std::vector<ProtocolEvent>& events);  // by the protocol, for one check

  const Scene& scene;
  Simulation& sim;
  ProtocolCommon& common;
  std::vector<ProtocolEvent>& events;
  // preparation trials: where they restart from, the initial state, the step of the last restart
  RestartPoints& restart;
  const Data& initial;
  std::int64_t& restart_step;

  void event(ProtocolEvent::Kind kind, std::string text) { events.push_back({kind, std::move(text)}); }
  // the stage ends at this step; the protocol starts the next one after the check returns
  void end_stage() { end_ = true; }
  bool ended() const { return end_; }
  // e, Z, Z_mech, q/p, p and eps_1 of the current state, for event texts
  std::string summary() const;
  // strains of the current stage (compression positive): eps_1 axial (y), eps_2 lateral (x)
  double eps_1() const { return sim.strains().eps_yy - common.eps0_yy; }
  double eps_2() const { return sim.strains().eps_xx - common.eps0_xx; }
  // the cell's shear from the stage start, compression positive as the other strains (so that
  // sigma_xy and gamma_xy share their sign): gamma_xy = -(H H0^-1)_xy, positive when the top of
  // the cell has moved along -x
  double gamma_xy() const { return -(sim.cell().H * common.cell0().inverse())(0, 1); }
  // q over the mean stress at the stage start (undrained: the cyclic stress ratio's measure)
  double q_over_p0() const;
  // the stage's damping coefficient (or `alpha` when >= 0) in the material's mode
  void set_damping(double alpha = -1.0);
  // A reversal of a cyclic stage at this step: the events, then the next phase; at the end of
  // an unloading the cycle is counted, and the stage ends after `cycles` of them. Returns
  // true when the stage ended.
  bool reverse(int cycles);

 private:
  const Protocol& protocol_;
  bool end_ = false;
};

// a cyclic kind's check_state: "" or the cycle past its last that a checkpoint says it is in
inline std::string cycle_past_the_last(const ProtocolCommon& c, int cycles) {
  return c.cycle >= cycles ? "cycle " + std::to_string(c.cycle + 1) + " of " + std::to_string(cycles) : std::string();
}

// a cyclic kind's estimated steps: a first loading 0 -> +A, then 2A per half cycle, that is
// A (4 cycles - 1) / increment
inline std::int64_t cyclic_steps(double amplitude, int cycles, double increment) {
  return static_cast<std::int64_t>(std::llround(amplitude * (4.0 * cycles - 1.0) / increment));
}

// Defaults for what a kind need not say; a kind derives from it and hides what it owns.
struct StageKindDefaults {
  static constexpr StageTraits kTraits{};
  // the stage's label (e.g. "compression 25 kPa"); `name` is the stage's name
  template <class State> std::string label(const std::string& name, const ProtocolCommon&, const State&) const {
    return name;
  }
  // what a fresh stage sets up before its first apply
  template <class State> void begin(StageRun&, State&) const {}
  // the kind's parameters read from one [[stage]]; `has(key)` says whether the file gave it,
  // `index` is the stage's position. Returns "" or what is wrong, with the fix
  template <class Has> std::string validate(const Has&, int) { return {}; }
  // after a checkpoint is read: "" or what in its state this stage cannot be in
  template <class State> std::string check_state(const ProtocolCommon&, const State&) const { return {}; }
  // steps of the stage when they are known in advance (-1: it ends at a state, open-ended)
  std::int64_t estimated_steps() const { return -1; }
  // a preparation: its expected steps (estimate.cpp)
  void estimate_preparation(StageEstimate&) const {}
  // the largest mean stress the stage drives the sample to (Pa), 0 if it does not say
  double peak_mean_stress_Pa() const { return 0.0; }
  // a preparation: the isotropic stress it leaves the sample at (Pa), 0 if it is none
  double prepared_stress_Pa() const { return 0.0; }
  // the steps of one half cycle, for sampling (0: not known)
  std::int64_t half_cycle_steps() const { return 0; }
  // pairs of keys that stand for each other (a reversal at a strain or at a stress): an
  // override of one removes the other from the stage
  std::vector<std::pair<std::string, std::string>> alternatives() const { return {}; }
  // keys it had once, each with what replaces it (refused with that fix)
  std::vector<std::pair<std::string, std::string>> retired_keys() const { return {}; }
  // its plots, given its state (its target, trials, turning stresses)
  template <class State> std::vector<StagePlot> plots(const ProtocolCommon&, const State&) const {
    return {{"", "step", "p_kPa"}, {"", "step", "void_ratio"}, {"", "step", "Z"}, {"", "eps_1", "q_over_p"}};
  }
  // what it found, from its rows (e.g. the cycles to liquefaction), for summaries and sweeps
  std::vector<std::pair<std::string, double>> results(const std::vector<SeriesRow>&) const { return {}; }
  // scene keys that only steer the boundary control, safe to change between steps (the GUI)
  std::vector<std::string> live_keys() const { return {}; }
};

}  // namespace ovallab
