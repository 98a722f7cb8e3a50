// What a run will cost before it runs: steps and wall time, for `ovallab info`, the progress
// bar and the sweep's Slurm resources. The shear of an amplitude-reversed stage is counted
// exactly; a preparation ends at equilibrium, so it is estimated from a model measured on this
// project's scenes (see the constants in estimate.cpp) with the range seen.
#pragma once

#include <cstdint>
#include <string>

#include "ovallab/protocol/scene.h"

namespace ovallab {

struct RunEstimate {
  std::int64_t shear_steps = 0;        // of the stages that know them: exact for amplitude reversals
  int open_ended_stages = 0;           // test stages that end at a stress (csr, turning stresses): not counted
  std::int64_t preparation_steps = 0;  // expected, over every trial
  std::int64_t preparation_low = 0, preparation_high = 0;  // the range seen on this kind of scene
  double trials = 1;                   // expected preparation trials
  double shear_rate = 0;               // particle-steps/s expected of the shear (dense packing)
  double preparation_rate = 0;         // and of the preparation (a gas rebuilds its lists often)
  std::int64_t grains = 0;
  double seconds() const;              // expected wall time
  double seconds_low() const, seconds_high() const;
};

RunEstimate estimate_run(const Scene& scene, const ParticleTable& particles, int threads);

// the steps left of a run, from the estimate and the steps it has taken in its preparation
// (every trial's) or its shear; a preparation past its estimate is given a tenth more of it
std::int64_t estimated_steps_left(const RunEstimate& e, std::int64_t preparation_done_steps, bool in_shear,
                                  std::int64_t shear_steps_done);

}  // namespace ovallab
