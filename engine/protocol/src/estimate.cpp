#include "ovallab/protocol/estimate.h"

#include <algorithm>
#include <cmath>

#include "ovallab/engine/measures.h"

namespace ovallab {
namespace {

// Measured on this project's scenes (bench/paper.sh with SCENES for quick and paper_disks, 2
// cores, 2026-12-16; the table of docs/paper.md; the preparation's own model is the
// compression stage's, compression.cpp): the engine runs dense ovals at 6.8e6 particle-steps/s
// per thread once a thread has 2048 grains or more (fewer run on one thread), 1.3 times that
// for 1024 grains or fewer (they stay in cache), disks at 1.4 times the ovals' rate; a
// preparation at 1.05 of the shear's. This machine's speed drifts by up to 50 % over minutes:
// the estimate is good to about that.
constexpr double kRatePerThread = 6.8e6, kGrainsPerThread = 2048, kPreparationRate = 1.05;
constexpr double kSmallSceneGrains = 1024, kSmallSceneFactor = 1.3, kDiskRateFactor = 1.4;

}  // namespace

double RunEstimate::seconds() const {
  return static_cast<double>(grains) * (static_cast<double>(shear_steps) / shear_rate +
                                        static_cast<double>(preparation_steps) / preparation_rate);
}
double RunEstimate::seconds_low() const {
  return static_cast<double>(grains) * (static_cast<double>(shear_steps) / shear_rate +
                                        static_cast<double>(preparation_low) / preparation_rate);
}
double RunEstimate::seconds_high() const {
  return static_cast<double>(grains) * (static_cast<double>(shear_steps) / shear_rate +
                                        static_cast<double>(preparation_high) / preparation_rate);
}

RunEstimate estimate_run(const Scene& scene, const ParticleTable& particles, int threads) {
  RunEstimate r;
  r.grains = static_cast<std::int64_t>(particles.size());
  const double used = std::clamp(static_cast<double>(particles.size()) / kGrainsPerThread, 1.0, static_cast<double>(std::max(1, threads)));
  bool disks = true;
  for (const auto& g : particles.shape) disks = disks && g.disk;
  r.shear_rate = kRatePerThread * used * (disks ? kDiskRateFactor : 1.0) *
                 (static_cast<double>(particles.size()) <= kSmallSceneGrains ? kSmallSceneFactor : 1.0);
  r.preparation_rate = kPreparationRate * r.shear_rate;
  // the stages that know their steps, and the test stages that end at a stress
  for (const auto& st : scene.stages) {
    const std::int64_t k = std::visit([](const auto& kind) { return kind.estimated_steps(); }, st.params);
    if (k >= 0) r.shear_steps += k;
    else if (!st.traits().preparation) ++r.open_ended_stages;
  }
  // each preparation stage adds its steps, from the void ratio the one before left
  StageEstimate est;
  est.disks = disks;
  {
    const Sample s = build_sample(scene);
    est.e0 = void_ratio(s.cell, s.particles);
  }
  for (const auto& st : scene.stages) std::visit([&](const auto& k) { k.estimate_preparation(est); }, st.params);
  const double prep = est.steps, low = est.low, high = est.high;
  r.trials = est.trials;
  r.preparation_steps = static_cast<std::int64_t>(std::llround(prep));
  r.preparation_low = static_cast<std::int64_t>(std::llround(low));
  r.preparation_high = static_cast<std::int64_t>(std::llround(high));
  return r;
}

std::int64_t estimated_steps_left(const RunEstimate& e, std::int64_t preparation_done_steps, bool in_shear,
                                  std::int64_t shear_steps_done) {
  const std::int64_t shear_left = std::max<std::int64_t>(0, e.shear_steps - shear_steps_done);
  if (in_shear) return shear_left;
  return shear_left + std::max(e.preparation_steps / 10, e.preparation_steps - preparation_done_steps);
}

}  // namespace ovallab
