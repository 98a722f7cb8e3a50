// Constant-volume ("undrained") cyclic shear: y strained at a fixed increment per step and x
// by its negative, so that eps_xx + eps_yy = 0 exactly at every step (the cell's area changes
// by the increment squared per step, 4e-14 at 2e-7: the incremental strain's second order).
// The mean stress it loses is the equivalent pore pressure du = p0 - p, r_u = du / p0. Cycles
// reverse at an axial strain amplitude or at q = +-CSR p0 (the cyclic stress ratio against the
// mean stress at the stage start); the stage reports the cycle at which a liquefaction
// criterion is met (r_u, a double-amplitude axial strain, or Z), and stops there when asked.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "ovallab/protocol/stage_kind.h"

namespace ovallab {

struct ConstantVolumeStage : StageKindDefaults {
  static constexpr const char* kType = "constant_volume";
  static constexpr const char* kDefaultName = "undrained cyclic shear";
  static constexpr StageTraits kTraits{.cyclic = true, .preparation = false, .paper_figures = false, .undrained = true, .needs_packing = true};

  double friction = 0.5;
  double strain_increment = 2e-7;  // axial (y) strain per step; x strained by its negative
  double amplitude = 0.0;          // reversal at |eps_1| = amplitude, or
  double csr = 0.1;                // at q = +-csr p0
  int cycles = 20;                 // at the most
  // liquefaction: "r_u" (r_u >= r_u_limit), "strain" (the axial strain between two reversals,
  // the double amplitude, >= da_strain_limit), "Z" (Z < Z_limit) or "none"; a half cycle that
  // runs to max_axial_strain without reversing is liquefaction by flow (in the first loading:
  // a CSR the packing cannot hold, an error)
  std::string liquefaction = "r_u";
  double r_u_limit = 0.95;
  double da_strain_limit = 0.05;
  double Z_limit = 2.0;
  bool stop_at_liquefaction = true;
  double max_axial_strain = 0.1;

  struct State {
    std::int32_t liquefied = 0;   // the criterion was met
    double N_L = 0;               // at this many cycles (half-cycle resolution: 2.5 = in cycle 3's loading)
    double eps1_reversal = 0;     // eps_1 at the last reversal (0 at the start)
    double peak_q_over_p0 = 0;    // the largest |q| / p0 so far
    template <class S, class F> static void fields(S& s, F&& f) {
      f(s.liquefied), f(s.N_L), f(s.eps1_reversal), f(s.peak_q_over_p0);
    }
  };

  static void keys(schema::KindKeys<ConstantVolumeStage>& k);
  template <class Has> std::string validate(const Has& has, int) {
    // an amplitude without a CSR replaces the default CSR
    if (has("amplitude") && !has("csr")) csr = 0.0;
    if ((amplitude > 0) == (csr > 0))
      return "needs exactly one reversal rule: amplitude (axial strain) or csr (q = +-csr p0)";
    if (amplitude >= max_axial_strain) return "amplitude must be below max_axial_strain";
    return {};
  }
  std::vector<std::pair<std::string, std::string>> alternatives() const { return {{"amplitude", "csr"}}; }
  std::string label(const std::string& name, const ProtocolCommon&, const State& s) const;
  std::string check_state(const ProtocolCommon& c, const State&) const;
  std::string describe(const std::string& name) const;
  std::int64_t estimated_steps() const;
  std::int64_t half_cycle_steps() const;
  std::vector<std::string> live_keys() const;
  std::vector<StagePlot> plots(const ProtocolCommon& c, const State&) const;
  std::vector<std::pair<std::string, double>> results(const std::vector<SeriesRow>& rows) const;

  void apply(StageRun& run, State& s) const;
  void check(StageRun& run, State& s) const;

 private:
  void liquefy(StageRun& run, State& s, const std::string& why) const;
};

}  // namespace ovallab
