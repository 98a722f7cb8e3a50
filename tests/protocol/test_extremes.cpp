// The cheap cases of the extremes matrix (bench/extremes.sh runs the whole of it on the quick
// scene): at each extreme the tiny scene either runs to its end with a bounded energy residual
// and finite rows, or stops with a message that names the cause and the fix. Never a NaN.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "ovallab/engine/error.h"
#include "ovallab/protocol/run.h"

namespace ovallab {
namespace {

struct Outcome {
  bool finished = false;
  std::string error;
  double worst_residual = 0, largest_inertial_number = 0;
  bool all_finite = true;
  std::size_t rows = 0;
};

Outcome run_tiny(const std::vector<std::string>& set) {
  Outcome o;
  Scene scene = load_scene(OVALLAB_TESTDATA "/tiny.toml", set);
  std::unique_ptr<Run> run;
  try {
    run = std::make_unique<Run>(scene);
    while (!run->done()) run->step();
    o.finished = true;
  } catch (const Error& e) {
    o.error = e.what();
  }
  if (!run) return o;
  for (const SeriesRow& r : run->series()) {
    for (double v : {r.eps_1, r.p_Pa, r.q_over_p, r.Z, r.ke_J, r.work_J, r.elastic_J, r.energy_residual})
      o.all_finite = o.all_finite && std::isfinite(v);
    o.worst_residual = std::max(o.worst_residual, std::fabs(r.energy_residual));
    if (r.stage == 1) o.largest_inertial_number = std::max(o.largest_inertial_number, r.inertial_number);
  }
  o.rows = run->series().size();
  return o;
}

TEST(Extremes, StablePointsRunToTheEndWithABoundedResidual) {
  const std::vector<std::vector<std::string>> cases = {
      {"sample.aspect_ratio=5"},
      {"sample.a_min_m=0.25e-3", "time.dt_fraction=0.3"},  // size ratio 10 (a_max 2.5 mm)
      {"stage.2.friction=0"},
      {"stage.2.friction=10"},
      {"stage.2.damping_coefficient=0"},
      {"material.kn_N_m=1e10", "material.kt_N_m=1e10", "time.dt_fraction=0.2", "stage.1.unbalanced_tolerance=0.05"},
  };
  for (const auto& c : cases) {
    const Outcome o = run_tiny(c);
    EXPECT_TRUE(o.finished) << c.front() << ": " << o.error;
    EXPECT_TRUE(o.all_finite) << c.front();
    // stiff contacts take many short steps for little work in the first rows: looser there
    EXPECT_LT(o.worst_residual, c.front().rfind("material.kn", 0) == 0 ? 0.2 : 0.1) << c.front();
  }
}

TEST(Extremes, InertialNumberOfATenthRunsAndIsReported) {
  // the tiny scene's grains: d ~ 2 (a + b)/2 ~ 3.4 mm, sqrt(rho/p) = 0.163: 1.8e-4 per 1e-6 s is I ~ 0.1
  const Outcome o = run_tiny({"stage.2.strain_increment=1.8e-4", "stage.2.amplitude=0.01"});
  EXPECT_TRUE(o.finished) << o.error;
  EXPECT_TRUE(o.all_finite);
  EXPECT_GT(o.largest_inertial_number, 0.05);
  EXPECT_LT(o.worst_residual, 0.1);
}

TEST(Extremes, ContactsTooSoftStopWithTheGuardsMessage) {
  const Outcome o = run_tiny({"material.kn_N_m=1e5", "material.kt_N_m=1e5"});
  EXPECT_FALSE(o.finished);
  EXPECT_NE(o.error.find("loses its meaning"), std::string::npos) << o.error;
  EXPECT_NE(o.error.find("raise kn_N_m"), std::string::npos) << o.error;
  EXPECT_TRUE(o.all_finite);
}

TEST(Extremes, ForcedUnstableStepStopsOnTheEnergyWatchNeverWithNaN) {
  // the energy watch, not the blow-up check, stops it: an unstable step gains energy for
  // thousands of steps before any grain jumps a tenth of its size in one (without the watch
  // this run goes on and blows up later)
  const Outcome o = run_tiny({"time.dt_fraction=1.5", "time.force_unstable=true"});
  EXPECT_FALSE(o.finished);
  EXPECT_NE(o.error.find("energy balance is off"), std::string::npos) << o.error;
  EXPECT_EQ(o.error.find("blew up"), std::string::npos) << o.error;
  EXPECT_NE(o.error.find("reduce dt"), std::string::npos) << o.error;
  EXPECT_TRUE(o.all_finite) << "a row with a NaN was written";
}

TEST(Extremes, StepAboveCriticalIsRefusedUnlessForced) {
  const Outcome o = run_tiny({"time.dt_fraction=1.5"});
  EXPECT_FALSE(o.finished);
  EXPECT_NE(o.error.find("exceeds the critical step"), std::string::npos) << o.error;
  EXPECT_EQ(o.rows, 0u);
}

TEST(Extremes, ACellFourGrainsWideRunsToTheEnd) {
  // four grains across after the compression: still more than two bounding diameters, so one
  // image per pair holds and the whole protocol runs, shear included
  const Outcome o = run_tiny({"sample.columns=4", "sample.rows=8"});
  EXPECT_TRUE(o.finished) << o.error;
  EXPECT_TRUE(o.all_finite);
  EXPECT_LT(o.worst_residual, 0.1);
  EXPECT_GT(o.largest_inertial_number, 0.0) << "no shear rows";
}

TEST(Extremes, ACellThatShrinksBelowTwoDiametersStopsSayingSo) {
  // two or three grains across: wide enough at the start, but the compression shrinks the cell
  // until a grain could touch two images of one neighbour. It once ran on with one image per
  // pair and contacts missed (three across finished with exit 0; two ran into the deep-overlap
  // guard)
  for (const char* columns : {"sample.columns=2", "sample.columns=3"}) {
    const Outcome o = run_tiny({columns, "sample.rows=6"});
    EXPECT_FALSE(o.finished) << columns;
    EXPECT_NE(o.error.find("less than two grain diameters"), std::string::npos) << o.error;
    EXPECT_NE(o.error.find("has shrunk"), std::string::npos) << o.error;
    EXPECT_NE(o.error.find("more grains"), std::string::npos) << o.error;
    EXPECT_TRUE(o.all_finite);
  }
}

}  // namespace
}  // namespace ovallab
