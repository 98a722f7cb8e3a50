// The series' rotation columns (issue 32): the grains' rotations since the current half cycle
// began, measured against the angles the protocol took at its first step, and the same after a
// resume (the angles are in the checkpoint).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "ovallab/protocol/protocol.h"
#include "ovallab/protocol/run.h"
#include "../common/scratch.h"

namespace ovallab {
namespace {

// the tiny scene with two cycles and a larger amplitude, so that the grains turn by degrees
Scene rotation_scene() {
  Scene s = load_scene(OVALLAB_TESTDATA "/tiny.toml");
  auto& shear = std::get<CyclicShearStage>(s.stages[1].params);
  shear.cycles = 2;
  shear.amplitude = 0.004;
  shear.strain_increment = 4e-6;
  return s;
}

struct Expected {
  double mean = 0, mean_abs = 0, abs_sd = 0, beyond = 0;
};

// the four statistics written out longhand, against the angles the test kept itself
Expected expected(const std::vector<double>& theta, const std::vector<double>& theta0) {
  const double deg = 180.0 / M_PI;
  Expected e;
  const double n = static_cast<double>(theta.size());
  for (std::size_t i = 0; i < theta.size(); ++i) {
    const double d = (theta[i] - theta0[i]) * deg;
    e.mean += d / n;
    e.mean_abs += std::fabs(d) / n;
    e.beyond += std::fabs(d) > 5.0 ? 1.0 : 0.0;
  }
  e.beyond /= n;
  for (std::size_t i = 0; i < theta.size(); ++i) {
    const double r = std::fabs((theta[i] - theta0[i]) * deg) - e.mean_abs;
    e.abs_sd += r * r / (n - 1);
  }
  e.abs_sd = std::sqrt(e.abs_sd);
  return e;
}

TEST(Rotation, ColumnsCountFromTheStartOfTheHalfCycleTheRowBelongsTo) {
  const Scene scene = rotation_scene();
  Simulation sim = build_simulation(scene);
  Protocol protocol(scene, sim);
  std::vector<ProtocolEvent> events;
  // the angles at the first step of each half cycle (of each stage outside them), kept here
  std::vector<double> theta0;
  int stage = -1, cycle = -1, phase = -1, reversals = 0;
  double largest = 0;
  while (!protocol.done()) {
    const ProtocolState& st = protocol.state();
    if (st.stage != stage || st.cycle != cycle || st.phase != phase) {
      theta0 = sim.data().theta;
      stage = st.stage, cycle = st.cycle, phase = st.phase;
    }
    events.clear();
    protocol.step(events);
    // every step of the shear, every 50th of the compression (a row costs the fabric)
    if (protocol.step_labels().stage == 0 && sim.step_count() % 50 != 0 && events.empty()) continue;
    const SeriesRow r = protocol.measure();
    const Expected e = expected(sim.data().theta, theta0);
    ASSERT_NEAR(r.rot_mean_deg, e.mean, 1e-12) << "step " << r.step;
    ASSERT_NEAR(r.rot_mean_abs_deg, e.mean_abs, 1e-12) << "step " << r.step;
    ASSERT_NEAR(r.rot_abs_sd_deg, e.abs_sd, 1e-12) << "step " << r.step;
    ASSERT_NEAR(r.rot_beyond_5deg, e.beyond, 1e-15) << "step " << r.step;
    for (const auto& ev : events)
      if (ev.kind == ProtocolEvent::Kind::Reversal) {
        ++reversals;
        // the row of the reversal counts the half cycle it ends: not yet reset
        EXPECT_GT(r.rot_mean_abs_deg, 0.05) << "reversal " << reversals;
        largest = std::max(largest, r.rot_mean_abs_deg);
      }
  }
  EXPECT_EQ(reversals, 4);
  EXPECT_GT(largest, 0.2);  // the grains did turn: the check above compared more than zeros
}

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A run stopped in the middle of a half cycle and resumed writes the rotation columns of the
// run that never stopped, to the last digit (a reference taken again at the resume would count
// from there)
TEST(Rotation, ReferenceAnglesSurviveAResume) {
  const Scene scene = rotation_scene();
  const auto base = ovallab::test::scratch("rotation_resume");
  std::filesystem::remove_all(base);
  std::filesystem::create_directories(base);
  {
    ovallab::Run a(scene, (base / "a").string());
    while (!a.protocol().done()) a.step();
    a.finish();
  }
  std::int64_t stopped = 0;
  {
    ovallab::Run b(scene, (base / "b").string());
    // stop halfway through the first unloading
    while (!(b.protocol().state().stage == 1 && b.protocol().state().phase == 1 && b.protocol().eps_1() < 0.002)) b.step();
    stopped = b.sim().step_count();
    b.write_checkpoint();
  }
  {
    std::unique_ptr<ovallab::Run> c = ovallab::Run::resume((base / "b").string());
    while (!c->protocol().done()) c->step();
    c->finish();
  }
  const std::string sa = slurp(base / "a" / "series.csv"), sb = slurp(base / "b" / "series.csv");
  ASSERT_FALSE(sa.empty());
  EXPECT_EQ(sa, sb) << "stopped at step " << stopped;
  // the header has the columns
  EXPECT_NE(sa.find("rot_mean_deg,rot_mean_abs_deg,rot_abs_sd_deg,rot_beyond_5deg"), std::string::npos);
  std::filesystem::remove_all(base);
}

}  // namespace
}  // namespace ovallab
