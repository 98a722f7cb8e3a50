// Cyclic simple shear in the periodic cell: the cell's off-diagonal term cycled (the top along
// -+x, gamma_xy = -(H H0^-1)_xy, compression positive as sigma_xy, between +-gamma_amplitude),
// its width held (eps_xx = 0) and syy held by the servo. The principal axes of the stress and of the strain rotate; the series
// reports both (stress_axis_deg, strain_axis_deg). A tilt beyond half the cell's width, where
// the cell would have to be flipped to its other image (LAMMPS fix deform's flip), is refused.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "ovallab/protocol/stage_kind.h"

namespace ovallab {

struct SimpleShearStage : StageKindDefaults {
  static constexpr const char* kType = "simple_shear";
  static constexpr const char* kDefaultName = "cyclic simple shear";
  static constexpr StageTraits kTraits{.cyclic = true, .preparation = false, .paper_figures = false};

  double friction = 0.5;
  double shear_increment = 2e-7;     // gamma_xy per step
  double gamma_amplitude = 0.005;    // reversal at gamma_xy = +-amplitude
  double normal_stress_Pa = 1e5;     // syy held by the servo
  int cycles = 2;
  double max_strain_increment = 2e-5;  // servo cap on y
  double servo_gain = 0.2;

  struct State {
    template <class S, class F> static void fields(S&, F&&) {}
  };

  static void keys(schema::KindKeys<SimpleShearStage>& k);
  std::string check_state(const ProtocolCommon& c, const State&) const;
  std::string describe(const std::string& name) const;
  std::int64_t estimated_steps() const;
  double peak_mean_stress_Pa() const { return normal_stress_Pa; }
  std::int64_t half_cycle_steps() const { return static_cast<std::int64_t>(2 * gamma_amplitude / shear_increment); }
  std::vector<std::string> live_keys() const { return {"normal_stress_Pa", "shear_increment", "gamma_amplitude"}; }
  std::vector<StagePlot> plots(const ProtocolCommon& c, const State&) const;

  void apply(StageRun& run, State& s) const;
  void check(StageRun& run, State& s) const;
};

}  // namespace ovallab
