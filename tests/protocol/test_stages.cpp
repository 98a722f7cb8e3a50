// The stage kinds beyond the paper's, against exact conditions: constant volume keeps
// eps_xx + eps_yy at round-off every step and reports liquefaction; stress-controlled cycles
// turn at the asked q within the servo's tolerance; simple shear moves the grains by a known
// affine field whose principal axes rotate as the closed form says. And their bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "ovallab/engine/error.h"
#include "ovallab/protocol/protocol.h"
#include "ovallab/protocol/run.h"

namespace ovallab {
namespace {

// 72 ovals compressed to 100 kPa (loose: with friction 0.5), then `stage`
Scene tiny_with(const std::string& stage, const std::string& prep_friction = "0.5") {
  const std::string text = R"(
name = "tiny"
seed = 3
threads = 1
[sample]
columns = 6
rows = 12
aspect_ratio = 1.43
[[stage]]
type = "compression"
pressures_Pa = [100e3]
max_strain_increment = 5e-5
friction = )" + prep_friction + R"(
[[stage]]
)" + stage + R"(
[output]
series_every = 50
)";
  return parse_scene(text, "tiny_stage.toml");
}

TEST(ConstantVolume, KeepsTheVolumetricStrainAtRoundOffEveryStepAndReportsLiquefaction) {
  const Scene scene = tiny_with("type = \"constant_volume\"\nstrain_increment = 2e-6\ncsr = 0.12\ncycles = 30\n");
  ovallab::Run run(scene);
  while (run.protocol().state().stage == 0) run.step();
  const double area0 = run.sim().cell().area();
  const double d = 2e-6;
  double worst = 0, biggest = 0;
  std::int64_t steps = 0;
  int reported = 0;
  double N_L = -1;
  while (!run.done()) {
    run.step();
    ++steps;
    const double e1 = run.protocol().eps_1(), e2 = run.protocol().eps_2();
    worst = std::max(worst, std::fabs(e1 + e2));
    biggest = std::max(biggest, std::fabs(e1));
    for (const auto& e : run.events())
      if (e.kind == ProtocolEvent::Kind::Reported && e.text.rfind("liquefaction at N_L = ", 0) == 0)
        ++reported, N_L = std::stod(e.text.substr(22));
  }
  ASSERT_GT(steps, 1000);
  // the increments cancel exactly; their sums round apart by an ulp of the strain per step at most
  EXPECT_LT(worst, 1e-16 * static_cast<double>(steps) * std::max(biggest, 1.0)) << "eps_xx + eps_yy";
  EXPECT_LT(worst, 1e-12);
  // the area moves by the increment squared per step, the incremental strain's second order
  EXPECT_LT(std::fabs(run.sim().cell().area() / area0 - 1), 1.01 * static_cast<double>(steps) * d * d);
  // the loose packing liquefies: r_u reaches 0.95 once, reported with its cycle, and the rows
  // give the same N_L as the event
  ASSERT_EQ(reported, 1);
  const auto rows = rows_of_stage(run.series(), 1);
  const auto results = stage_results(scene, 1, rows);
  ASSERT_FALSE(results.empty());
  EXPECT_EQ(results.front().first, "N_L");
  EXPECT_EQ(results.front().second, N_L);
  EXPECT_GE(rows.back().r_u, 0.95);
  EXPECT_NEAR(rows.back().du_Pa, rows.front().p_Pa + rows.front().du_Pa - rows.back().p_Pa, 1e-9 * rows.back().du_Pa);
  // a drained stage reports no pore pressure
  for (const auto& r : rows_of_stage(run.series(), 0)) ASSERT_EQ(r.r_u, 0.0);
}

TEST(ConstantVolume, CsrAboveWhatThePackingHoldsIsStoppedWithTheCauseAndTheFix) {
  const Scene scene = tiny_with("type = \"constant_volume\"\nstrain_increment = 2e-6\ncsr = 0.95\nmax_axial_strain = 0.02\n");
  ovallab::Run run(scene);
  try {
    while (!run.done()) run.step();
    FAIL() << "a CSR of 0.95 was held";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("q never reached csr p0"), std::string::npos) << m;
    EXPECT_NE(m.find("the packing holds q/p0 up to"), std::string::npos) << m;
    EXPECT_NE(m.find("Lower csr below"), std::string::npos) << m;
  }
}

// Issue 34, item 13: Z_limit = 6 is met by the packing as prepared (Z about 4), at the stage's
// first step; the message said "Lower csr below 0.00139", naming a key that was not at fault
TEST(ConstantVolume, ALiquefactionCriterionMetAtTheStartNamesItsLimit) {
  ovallab::Run run(tiny_with("type = \"constant_volume\"\ncsr = 0.1\nliquefaction = \"Z\"\nZ_limit = 6\n"));
  try {
    while (!run.done()) run.step();
    FAIL() << "Z_limit = 6 ran";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("the liquefaction criterion Z < Z_limit = 6 is met at the stage start"), std::string::npos) << m;
    EXPECT_NE(m.find("lower Z_limit below"), std::string::npos) << m;
    EXPECT_EQ(m.find("csr"), std::string::npos) << m;
  }
}

TEST(StressCycles, TurnsAtTheAskedStressRatioWithinTheServoTolerance) {
  const double csr = 0.25, tol = 0.005;
  // a target that moves faster than the servo follows (1 kPa per step): the turn must wait for
  // the measured stresses, not only for the target
  const Scene scene = tiny_with("type = \"stress_cycles\"\ncsr = 0.25\nstress_increment_Pa = 1000\ncycles = 2\n", "0.0");
  ovallab::Run run(scene);
  int turns = 0;
  while (!run.done()) {
    run.step();
    for (const auto& e : run.events()) {
      if (e.kind != ProtocolEvent::Kind::Reversal) continue;
      const auto& s = run.sim().stress().sigma;
      const double p = mean_stress_p(s), q = deviator_q(s), want = turns % 2 == 0 ? csr : -csr;
      // syy = sxx (1 +- csr) / (1 -+ csr) at the turn, sxx = 100 kPa: each within its tolerance,
      // so q/p within about twice it of the asked ratio
      const double syy = 1e5 * (turns % 2 == 0 ? (1 + csr) / (1 - csr) : (1 - csr) / (1 + csr));
      EXPECT_NEAR(s(1, 1) / syy, 1.0, tol) << e.text;
      EXPECT_NEAR(s(0, 0) / 1e5, 1.0, tol) << e.text;
      EXPECT_NEAR(q / p, want, 2 * tol) << e.text;
      ++turns;
    }
  }
  EXPECT_EQ(turns, 4);
}

TEST(StressCycles, TurningStressBeyondTheStrengthIsStoppedWithTheCause) {
  const Scene scene = tiny_with("type = \"stress_cycles\"\ncsr = 0.95\nstress_increment_Pa = 500\nmax_axial_strain = 0.02\n");
  ovallab::Run run(scene);
  try {
    while (!run.done()) run.step();
    FAIL() << "q/p = 0.95 was reached";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("lower csr"), std::string::npos) << e.what();
  }
}

// Simple shear of grains that touch nothing (the engine's shear control, the measures the
// series reports): they ride the affine field x = F x0 exactly, F = [[1, g], [0, 1]], and the
// cell's compression axis turns as the closed form says, tan 2 theta = 2 / g from y.
TEST(SimpleShear, GrainsFollowTheAffineFieldAndItsAxesRotateAsTheClosedForm) {
  const std::string text = R"(
threads = 1
[sample]
columns = 8
rows = 8
aspect_ratio = 1.43
gap = 2.0
[[stage]]
type = "simple_shear"
)";
  Simulation sim = build_simulation(parse_scene(text, "affine.toml"));
  sim.evaluate();
  const Eigen::Matrix2d H0 = sim.cell().H;
  std::vector<Eigen::Vector2d> x0;
  const auto& st = sim.state();
  for (std::size_t p = 0; p < st.size(); ++p) x0.push_back(H0 * Eigen::Vector2d(st.sx[p], st.sy[p]));
  BoundaryControl c;  // x and y strained by 0, the top along +x
  c.shear_increment = 1e-4;
  sim.set_control(c);
  for (const int steps : {1000, 1500}) {
    sim.run(steps);
    ASSERT_EQ(sim.stress().n_contacts, 0) << "the grains were to touch nothing";
    const Eigen::Matrix2d F = sim.cell().H * H0.inverse();
    const double g = F(0, 1);
    EXPECT_NEAR(F(0, 0), 1.0, 1e-15);  // H H0^-1 rounds
    EXPECT_EQ(F(1, 0), 0.0);
    EXPECT_NEAR(F(1, 1), 1.0, 1e-15);
    EXPECT_NEAR(g, 1e-4 * (steps == 1000 ? 1000 : 2500), 1e-12);
    for (std::size_t p = 0; p < st.size(); ++p) {
      const Eigen::Vector2d x = sim.cell().H * Eigen::Vector2d(st.sx[p], st.sy[p]);
      ASSERT_NEAR((x - F * x0[p]).norm(), 0.0, 1e-15) << "grain " << p;  // no fluctuation: v = 0
    }
    const double theta = 0.5 * std::atan2(2.0, g) * 180 / M_PI;
    EXPECT_NEAR(strain_axis_deg(sim.cell().H, H0), theta, 1e-9) << "g = " << g;
  }
  EXPECT_NEAR(strain_axis_deg(sim.cell().H, H0), 41.4375, 1e-4);  // g = 0.25: 45 deg turned by 3.56
}

TEST(SimpleShear, AmplitudeThatWouldFlipTheCellIsRefused) {
  // the quick sample's cell is twice as tall as wide: a tilt of 0.3 of its height is beyond
  // half its width
  const Scene scene = tiny_with("type = \"simple_shear\"\ngamma_amplitude = 0.3\n");
  ovallab::Run run(scene);
  try {
    while (!run.done()) run.step();
    FAIL() << "the cell was tilted beyond half its width";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("beyond half its width"), std::string::npos) << m;
    EXPECT_NE(m.find("lower gamma_amplitude to at most"), std::string::npos) << m;
  }
}

TEST(SimpleShear, ShearsUnderItsNormalStressAndReversesAtTheAmplitude) {
  const Scene scene = tiny_with("type = \"simple_shear\"\nshear_increment = 2e-6\ngamma_amplitude = 0.004\ncycles = 1\n", "0.0");
  ovallab::Run run(scene);
  int reversals = 0;
  double axis_max = 0;
  while (!run.done()) {
    run.step();
    if (run.protocol().state().stage == 1 && run.protocol().state().started) {
      const SeriesRow r = run.protocol().measure();
      axis_max = std::max(axis_max, std::fabs(r.stress_axis_deg));
    }
    for (const auto& e : run.events())
      if (e.kind == ProtocolEvent::Kind::Reversal) {
        const double g = run.protocol().measure().gamma_xy;
        EXPECT_NEAR(std::fabs(g), 0.004, 2.01e-6) << e.text;
        EXPECT_NEAR(run.sim().stress().sigma(1, 1) / 1e5, 1.0, 0.05);
        ++reversals;
      }
  }
  EXPECT_EQ(reversals, 2);
  EXPECT_GT(axis_max, 20.0);  // the principal stress turns towards the shear's diagonal
}

// stop_at_liquefaction = false: the criterion is reported once, at its row, and the stage goes
// on past it (to its cycles, or to the flow that ends it)
TEST(ConstantVolume, LiquefactionReportedWithoutStoppingWhenAsked) {
  const Scene scene = tiny_with(
      "type = \"constant_volume\"\nstrain_increment = 2e-6\ncsr = 0.12\ncycles = 30\nstop_at_liquefaction = false\n"
      "max_axial_strain = 0.03\n");
  ovallab::Run run(scene);
  int reported = 0;
  std::int64_t step_at = -1;
  while (!run.done()) {
    run.step();
    for (const auto& e : run.events())
      if (e.kind == ProtocolEvent::Kind::Reported && e.text.rfind("liquefaction at N_L = ", 0) == 0)
        ++reported, step_at = run.sim().step_count();
  }
  ASSERT_EQ(reported, 1);
  const auto rows = rows_of_stage(run.series(), 1);
  ASSERT_FALSE(rows.empty());
  EXPECT_GT(rows.back().step, step_at) << "the stage stopped at liquefaction";
  bool row_at = false;
  for (const auto& r : rows) row_at = row_at || r.step == step_at;
  EXPECT_TRUE(row_at) << "the liquefaction step has no series row";
}

std::string error_of(const std::string& stage) {
  try {
    parse_scene("[[stage]]\ntype = \"compression\"\n[[stage]]\n" + stage, "bad_stage.toml");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

// each new kind's keys are checked by the schema: an unknown key, a value out of range, a
// choice not offered and two reversal rules at once each name the file, the line and the fix
TEST(StageKeys, BadKeysOfTheNewKindsNameFileLineAndFix) {
  const std::string u = error_of("type = \"constant_volume\"\ncsr_ratio = 0.2\n");
  EXPECT_NE(u.find("bad_stage.toml:5"), std::string::npos) << u;
  EXPECT_NE(u.find("'csr_ratio'"), std::string::npos) << u;
  EXPECT_NE(u.find("csr"), u.find("'csr_ratio'")) << u;  // the known keys are listed
  const std::string r = error_of("type = \"constant_volume\"\ncsr = 1.5\n");
  EXPECT_NE(r.find("bad_stage.toml:5"), std::string::npos) << r;
  EXPECT_NE(r.find("'csr' = 1.5 is out of range; allowed 0 .. 0.99"), std::string::npos) << r;
  const std::string l = error_of("type = \"constant_volume\"\nliquefaction = \"soon\"\n");
  EXPECT_NE(l.find("bad_stage.toml:5"), std::string::npos) << l;
  EXPECT_NE(l.find("not one of"), std::string::npos) << l;
  const std::string two = error_of("type = \"constant_volume\"\namplitude = 0.01\ncsr = 0.2\n");
  EXPECT_NE(two.find("bad_stage.toml:"), std::string::npos) << two;
  EXPECT_NE(two.find("exactly one reversal rule"), std::string::npos) << two;
  const std::string s = error_of("type = \"stress_cycles\"\nsyy_max_Pa = 1e5\nsyy_min_Pa = 2e5\n");
  EXPECT_NE(s.find("needs 0 < syy_min_Pa < syy_max_Pa"), std::string::npos) << s;
  const std::string g = error_of("type = \"simple_shear\"\ngamma_amplitude = 0.9\n");
  EXPECT_NE(g.find("bad_stage.toml:5"), std::string::npos) << g;
  EXPECT_NE(g.find("out of range"), std::string::npos) << g;
  const std::string q = error_of("type = \"cyclic_shear\"\nq_over_p_limit = 0.5\n");
  EXPECT_NE(q.find("type = \"stress_cycles\" with csr = limit"), std::string::npos) << q;
}

// Issue 34, item 13: a constant_volume or stress_cycles stage with nothing before it ran on the
// loose sample and failed saying "lower csr below 0" / "holds q/p up to about 0; lower csr";
// the scene is refused as read, naming what the stage needs
TEST(StageKeys, StagesThatNeedAPackingAreRefusedWithoutOne) {
  for (const std::string kind : {"constant_volume", "stress_cycles"}) {
    for (const std::string& text : {"[[stage]]\ntype = \"" + kind + "\"\n",
                                    "[[stage]]\ntype = \"" + kind + "\"\n[[stage]]\ntype = \"compression\"\n"}) {
      std::string m;
      try {
        parse_scene(text, "lone.toml");
      } catch (const Error& e) {
        m = e.what();
      }
      EXPECT_NE(m.find("lone.toml:1: [[stage]] 1 (" + kind + ") needs a prepared (compressed) packing before it"),
                std::string::npos) << m;
      EXPECT_NE(m.find("add a compression stage before it, or import a packing ([sample] import_csv)"), std::string::npos) << m;
    }
    // an imported packing is prepared
    EXPECT_NO_THROW(parse_scene("[sample]\nimport_csv = \"p.csv\"\ncell_x_m = 0.2\ncell_y_m = 0.1\n[[stage]]\ntype = \"" + kind + "\"\n",
                                "imported.toml"));
  }
}

}  // namespace
}  // namespace ovallab
