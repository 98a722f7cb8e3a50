// Unstable time steps and blow-ups stop with a message that names the cause and the fix.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "helpers.h"
#include "ovallab/engine/error.h"
#include "ovallab/engine/memory.h"

namespace ovallab {
namespace {

Sample small_grid() {
  GridSampleSpec spec;
  spec.columns = 4;
  spec.rows = 4;
  return make_grid_sample(spec);
}

TEST(Errors, UnstableTimeStepIsRefusedWithTheCriticalStep) {
  Sample s = small_grid();
  Material m;
  const CriticalStep crit = critical_time_step(s.particles, m);
  EngineOptions o;
  o.dt_s = 2.0 * crit.dt_s;
  try {
    Simulation sim(s.particles, s.state, s.cell, m, o);
    FAIL() << "an unstable dt was accepted";
  } catch (const Error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("critical step"), std::string::npos) << msg;
    std::ostringstream crit_text;
    crit_text << crit.dt_s;
    EXPECT_NE(msg.find(crit_text.str()), std::string::npos) << msg;
  }
  o.force_unstable_dt = true;
  EXPECT_NO_THROW(Simulation(s.particles, s.state, s.cell, m, o));
}

TEST(Errors, InjectedNanIsRefusedAndARunawayStopsTheRunNamingStepAndGrain) {
  Sample s = small_grid();
  Simulation sim(s.particles, s.state, s.cell, Material{}, EngineOptions{});
  sim.run(10);
  // an edit refuses a NaN before it reaches the engine, and changes nothing
  const ParticleState before = sim.state();
  try {
    sim.edit_state([](ParticleState& st) {
      st.vx[4] = 1e-3;
      st.vx[5] = std::numeric_limits<double>::quiet_NaN();
    });
    FAIL() << "a NaN was taken";
  } catch (const Error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("grain 5"), std::string::npos) << msg;
    EXPECT_NE(msg.find("vx"), std::string::npos) << msg;
  }
  EXPECT_EQ(sim.state().vx, before.vx) << "all or nothing";
  // a step that blows up (a dense packing at five times the critical step) stops the run
  Simulation dense = test::dense_packing(8, 8, 1.43, 1e5);
  dense.set_time_step(5.0 * dense.critical_step().dt_s, true);
  try {
    for (int k = 0; k < 100000; ++k) dense.step();
    FAIL() << "a runaway went unnoticed";
  } catch (const Error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("at step "), std::string::npos) << msg;
    EXPECT_NE(msg.find("grain"), std::string::npos) << msg;
    EXPECT_NE(msg.find("reduce dt"), std::string::npos) << msg;
  }
}

// what the machine cannot hold is refused naming the size asked for and what it has (a sample
// of 4096 x 4096 grains on a small machine died with std::bad_alloc)
TEST(Errors, MoreMemoryThanTheMachineHasIsRefusedWithItsSize) {
  EXPECT_GT(available_memory_bytes(), 0.0);  // Linux: /proc/meminfo
  try {
    check_memory(1e18, "a sample of 1e15 grains", "give fewer columns and rows");
    FAIL() << "1e18 bytes accepted";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("a sample of 1e15 grains: about 1e+09 GB needed; this machine has "), std::string::npos) << m;
    EXPECT_NE(m.find("available: give fewer columns and rows"), std::string::npos) << m;
  }
  EXPECT_NO_THROW(check_memory(1e6, "a megabyte", "-"));
}

TEST(Errors, CellNarrowerThanTwoGrainsIsRefused) {
  const OvalShape d = OvalShape::make(1.0, 1.0);
  Sample s = test::hand_sample(3.5, {d}, {{1.0, 1.0, 0.0}});
  EngineOptions o;
  o.dt_s = 1e-3;
  EXPECT_THROW(Simulation(s.particles, s.state, s.cell, Material{}, o), Error);
}

}  // namespace
}  // namespace ovallab
