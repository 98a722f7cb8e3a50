#include "ovallab/protocol/estimate.h"

#include <algorithm>
#include <cmath>

#include "ovallab/engine/measures.h"

namespace ovallab {
namespace {

// Measured on this project's scenes (bench/paper.sh with SCENES for quick and paper_disks, 2
// cores, 2026-12-16; the table of docs/paper.md):
// - a compression from the sparse grid is a gas (Z < 1) down to e ~ 0.25, then jams;
// - after jamming a trial settles for about 17 000 steps to a 5 % unbalanced force when
//   equilibrium is waited for at the last pressure only (ovals; the three paper samples' trials
//   took 11 800 to 55 000), longer to a stricter tolerance (as tol^-0.83: the quick scene's 1 %
//   took 64 000), 2.8 times as long for frictionless disks (paper_disks), and about 35 000 per
//   pressure when waited for at each one;
// - a target void ratio takes 3 trials (2 to 4 seen), the later ones from the first's gas
//   state when restart = "network";
// - the engine runs dense ovals at 6.8e6 particle-steps/s per thread once a thread has 2048
//   grains or more (fewer run on one thread), 1.3 times that for 1024 grains or fewer (they
//   stay in cache), disks at 1.4 times the ovals' rate; a preparation at 1.05 of the shear's.
//   This machine's speed drifts by up to 50 % over minutes: the estimate is good to about that.
constexpr double kGasEndVoidRatio = 0.25;
constexpr double kSettleLastSteps = 17000, kSettleEachSteps = 35000, kSettleTolerance = 0.05, kSettleExponent = 0.83;
constexpr double kDiskSettleFactor = 2.8;
constexpr double kTrials = 3;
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
  r.shear_steps = estimated_steps(scene, 0);
  // the void ratio of the initial sample
  double e0 = 0.0;
  {
    const Sample s = build_sample(scene);
    e0 = void_ratio(s.cell, s.particles);
  }
  double prep = 0, low = 0, high = 0;
  for (const auto& st : scene.stages) {
    const auto* c = st.as<CompressionStage>();
    if (!c) continue;
    const double e_final = c->target_void_ratio > 0 ? c->target_void_ratio : 0.12;
    const double gas_cap = c->gas_strain_increment > c->max_strain_increment ? c->gas_strain_increment : c->max_strain_increment;
    // natural strain per axis of an isotropic compression from e_a to e_b: ln((1+e_a)/(1+e_b)) / 2
    const auto strain = [](double ea, double eb) { return ea > eb ? 0.5 * std::log((1 + ea) / (1 + eb)) : 0.0; };
    const double gas = strain(e0, kGasEndVoidRatio) / gas_cap;
    const double dense = strain(std::min(e0, kGasEndVoidRatio), e_final) / c->max_strain_increment;
    const double strictness = std::pow(kSettleTolerance / c->unbalanced_tolerance, kSettleExponent) * (disks ? kDiskSettleFactor : 1.0);
    const double settle = strictness * (c->equilibrium == "last" ? kSettleLastSteps
                                                                  : kSettleEachSteps * static_cast<double>(c->pressures_Pa.size()));
    const double trial = dense + settle;
    if (c->target_void_ratio > 0) {
      const double first_gas = gas, later_gas = c->restart == "network" ? 0.0 : gas;
      prep += first_gas + trial + (kTrials - 1) * (later_gas + trial);
      low += first_gas + trial + 1 * (later_gas + trial);
      high += first_gas + trial + 3 * (later_gas + trial);
      r.trials = kTrials;
    } else {
      prep += gas + trial;
      low += gas + 0.6 * trial;
      high += gas + 2.0 * trial;
    }
    e0 = e_final;  // a later compression stage starts dense
  }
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
