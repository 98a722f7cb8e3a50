// The protocol: compression ends within its tolerances, shear reverses at the amplitude.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <unistd.h>

#include "ovallab/engine/error.h"
#include "ovallab/protocol/protocol.h"
#include "ovallab/files/output.h"
#include "ovallab/protocol/run.h"
#include "../common/scratch.h"

namespace ovallab {
namespace {

TEST(Protocol, CompressionEndsWithinTolerancesAndShearReversesAtAmplitude) {
  const Scene scene = load_scene(OVALLAB_TESTDATA "/tiny.toml");
  Simulation sim = build_simulation(scene);
  Protocol protocol(scene, sim);
  std::vector<ProtocolEvent> events;
  int levels = 0, reversals = 0;
  std::int64_t shear_start = -1;
  const auto& shear = std::get<CyclicShearStage>(scene.stages[1].params);
  while (!protocol.done()) {
    events.clear();
    protocol.step(events);
    for (const auto& e : events) {
      if (e.kind == ProtocolEvent::Kind::StageStart && protocol.state().stage == 1) shear_start = sim.step_count();
      if (e.kind == ProtocolEvent::Kind::LevelReached) {
        const double P = std::get<CompressionStage>(scene.stages[0].params).pressures_Pa[static_cast<std::size_t>(levels)];
        const auto& s = sim.stress().sigma;
        EXPECT_LT(std::fabs(s(0, 0) / P - 1), std::get<CompressionStage>(scene.stages[0].params).stress_tolerance);
        EXPECT_LT(std::fabs(s(1, 1) / P - 1), std::get<CompressionStage>(scene.stages[0].params).stress_tolerance);
        EXPECT_LT(unbalanced_force_ratio(sim.state(), sim.stress()), std::get<CompressionStage>(scene.stages[0].params).unbalanced_tolerance);
        ++levels;
      }
      if (e.kind == ProtocolEvent::Kind::Reversal) {
        // reversal at the amplitude, to within one strain increment
        const double e1 = protocol.eps_1();
        const double target = reversals % 2 == 0 ? shear.amplitude : -shear.amplitude;
        EXPECT_NEAR(e1, target, shear.strain_increment * 1.01) << e.text;
        ++reversals;
      }
    }
    ASSERT_LT(sim.step_count(), 2000000) << "protocol did not finish";
  }
  EXPECT_EQ(levels, 2);
  EXPECT_EQ(reversals, 2);
  // the cost estimate counts the shear steps exactly (compression counted as 0 here)
  ASSERT_GE(shear_start, 0);
  EXPECT_NEAR(static_cast<double>(sim.step_count() - shear_start), static_cast<double>(estimated_steps(scene, 0)), 2.0);
  // a row measured after the protocol ends still names the last stage and its last cycle
  const SeriesRow last = protocol.measure();
  EXPECT_EQ(last.stage, 1);
  EXPECT_EQ(last.cycle, shear.cycles);
  // the stage's strains start from zero and the lateral stress is held while shearing
  EXPECT_NEAR(sim.stress().sigma(0, 0) / 1e5, 1.0, 0.05);
}

TEST(Protocol, SeriesHeaderHasTheNamedColumns) {
  const std::string h = series_header();
  for (const char* c : {"step", "time_s", "stage", "cycle", "eps_1", "eps_2", "eps_v", "gamma", "sxx_Pa",
                        "syy_Pa", "sxy_Pa", "p_Pa", "q_Pa", "q_over_p", "void_ratio", "Z", "Z_mech",
                        "n_contacts", "n_sliding", "ke_J", "unbalanced", "dt_s"})
    EXPECT_NE(("," + h + ",").find(std::string(",") + c + ","), std::string::npos) << c;
  SeriesRow r;
  r.q_over_p = -0.25;
  const std::string line = series_line(r);
  EXPECT_EQ(std::count(line.begin(), line.end(), ','), std::count(h.begin(), h.end(), ','));
  EXPECT_NE(line.find("-0.25"), std::string::npos);
}

TEST(Protocol, UnreachableCompressionStopsWithAClearMessage) {
  Scene scene = load_scene(OVALLAB_TESTDATA "/tiny.toml");
  std::get<CompressionStage>(scene.stages[0].params).max_steps = 500;
  Simulation sim = build_simulation(scene);
  Protocol protocol(scene, sim);
  std::vector<ProtocolEvent> events;
  try {
    while (!protocol.done()) protocol.step(events);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("did not reach equilibrium in 500 steps"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("raise max_steps"), std::string::npos);
  }
}

}  // namespace
}  // namespace ovallab

namespace ovallab {
namespace {

Scene target_scene(double target) {
  Scene s = load_scene(OVALLAB_TESTDATA "/tiny.toml");
  auto& c = std::get<CompressionStage>(s.stages[0].params);
  c.pressures_Pa = {100e3};
  c.target_void_ratio = target;
  // 72 grains: e against the preparation friction scatters by several 1e-3 from trial to
  // trial, so the search is asked for what such a sample allows
  c.void_ratio_tolerance = 3e-3;
  return s;
}

// runs the first stage; returns the void ratio at its end
double prepare(const Scene& scene, int* restarts) {
  Simulation sim = build_simulation(scene);
  Protocol protocol(scene, sim);
  std::vector<ProtocolEvent> events;
  while (protocol.state().stage == 0) {
    events.clear();
    protocol.step(events);
    for (const auto& e : events) *restarts += e.kind == ProtocolEvent::Kind::Restart;
  }
  return void_ratio(sim.cell(), sim.particles());
}

TEST(Protocol, TargetVoidRatioIsReachedByPreparationFriction) {
  int restarts = 0;
  const double e0 = prepare(target_scene(0.0), &restarts);  // frictionless reference
  EXPECT_EQ(restarts, 0);
  const double target = e0 + 0.015;
  const double e = prepare(target_scene(target), &restarts);
  EXPECT_NEAR(e, target, 3e-3);
  EXPECT_GE(restarts, 2);  // frictionless, the upper bracket, then bisection
}

TEST(Protocol, UnreachableTargetVoidRatioGivesTheReachableRange) {
  int restarts = 0;
  const double e0 = prepare(target_scene(0.0), &restarts);
  try {
    prepare(target_scene(e0 - 0.02), &restarts);
    FAIL() << "a target denser than the frictionless packing was accepted";
  } catch (const Error& err) {
    const std::string m = err.what();
    EXPECT_NE(m.find("out of reach"), std::string::npos) << m;
    EXPECT_NE(m.find("reachable e >="), std::string::npos) << m;
  }
}

TEST(Protocol, UnreachableTargetTakesTheClosestPackingWhenAsked) {
  // disks at the ovals' void ratio: the frictionless packing is the closest there is
  int restarts = 0;
  const double e0 = prepare(target_scene(0.0), &restarts);
  Scene s = target_scene(e0 - 0.02);
  std::get<CompressionStage>(s.stages[0].params).unreachable = "closest";
  restarts = 0;
  const double e = prepare(s, &restarts);
  EXPECT_GE(restarts, 1);              // the first trial has friction, then the frictionless one
  EXPECT_NEAR(e, e0, 3e-3);            // the frictionless packing (trials scatter by a few 1e-3)
  EXPECT_GT(e, e0 - 0.02 + 5e-3);      // and not the target
}

}  // namespace
}  // namespace ovallab

namespace ovallab {
namespace {

std::uint64_t state_hash(const Simulation& sim) {
  std::uint64_t h = 1469598103934665603ull;
  auto mix = [&](const void* data, std::size_t bytes) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t k = 0; k < bytes; ++k) h = (h ^ p[k]) * 1099511628211ull;
  };
  const auto& s = sim.state();
  for (const auto* v : {&s.sx, &s.sy, &s.theta, &s.vx, &s.vy, &s.omega, &s.fx, &s.fy})
    mix(v->data(), v->size() * sizeof(double));
  mix(sim.cell().H.data(), 4 * sizeof(double));
  return h;
}

// A target-void-ratio trial restarts from the last state before the first contact: friction
// plays no part up to there, so the trial has the bits of a run from the initial sample with
// that friction.
TEST(Protocol, TrialRestartedBeforeTheFirstContactHasTheBitsOfARunFromTheGrid) {
  Scene scene = target_scene(0.2);  // looser than frictionless: at least one restart
  // two trials at the most: the protocol stops at the end of the second one, before it restarts
  std::get<CompressionStage>(scene.stages[0].params).max_trials = 2;
  Simulation sim = build_simulation(scene);
  Protocol protocol(scene, sim);
  std::vector<ProtocolEvent> events;
  std::int64_t restart_step = -1;
  double mu = 0;
  try {
    for (;;) {
      events.clear();
      protocol.step(events);
      for (const auto& e : events)
        if (e.kind == ProtocolEvent::Kind::Restart) restart_step = protocol.restart_step(), mu = state_of<CompressionStage>(protocol.state().kind).trial_friction;
    }
  } catch (const Error& e) {
    ASSERT_NE(std::string(e.what()).find("not reached within 2 trials"), std::string::npos) << e.what();
  }
  ASSERT_GT(restart_step, 0);  // not the initial sample: the sparse phase was kept
  const std::uint64_t trial = state_hash(sim);
  const std::int64_t trial_end = sim.step_count();
  // the same compression with that friction, from the grid
  Scene plain = scene;
  auto& c = std::get<CompressionStage>(plain.stages[0].params);
  c.target_void_ratio = 0;
  c.friction = mu;
  Simulation sim2 = build_simulation(plain);
  Protocol p2(plain, sim2);
  while (p2.state().stage == 0) {
    events.clear();
    p2.step(events);
  }
  EXPECT_EQ(sim2.step_count(), trial_end);
  EXPECT_EQ(state_hash(sim2), trial);
}

// A run stopped in a later trial and resumed from its checkpoint restarts its next trial from
// the same saved state as the run never stopped (the checkpoint carries it): the same bits at
// the end of the preparation, whichever state the trials restart from. (From the first contact
// a lost restart state would cost only time: a trial from the grid has the same bits; from a
// gas state of the network it would change the bits.)
TEST(Protocol, ResumedPreparationRestartsItsTrialsFromTheSameState) {
  int restarts = 0;
  const double e0 = prepare(target_scene(0.0), &restarts);
  for (const char* restart : {"first_contact", "network"}) {
    SCOPED_TRACE(restart);
    Scene scene = target_scene(e0 + 0.015);
    auto& c0 = std::get<CompressionStage>(scene.stages[0].params);
    c0.restart = restart;
    c0.gas_strain_increment = 1e-4;  // as in the paper's scenes: a gas phase to save states in
    const auto base = ovallab::test::scratch("prep_resume_" + std::string(restart));
    std::filesystem::remove_all(base);
    std::filesystem::create_directories(base);
    std::uint64_t whole = 0;
    std::int64_t whole_steps = 0;
    {
      ovallab::Run a(scene, (base / "a").string());
      while (a.protocol().state().stage == 0) a.step();
      whole = state_hash(a.sim());
      whole_steps = a.sim().step_count();
    }
    {
      ovallab::Run b(scene, (base / "b").string());
      int seen = 0;
      while (seen < 1 || b.sim().step_count() < b.protocol().restart_step() + 300) {
        b.step();
        for (const auto& e : b.events()) seen += e.kind == ProtocolEvent::Kind::Restart;
      }
      ASSERT_EQ(b.protocol().state().stage, 0);
      b.write_checkpoint();
    }
    std::unique_ptr<ovallab::Run> c = ovallab::Run::resume((base / "b").string());
    int later = 0;
    while (c->protocol().state().stage == 0) {
      c->step();
      for (const auto& e : c->events()) later += e.kind == ProtocolEvent::Kind::Restart;
    }
    EXPECT_GE(later, 1);  // the resumed run did restart a trial
    EXPECT_EQ(c->sim().step_count(), whole_steps);
    EXPECT_EQ(state_hash(c->sim()), whole);
    c.reset();
    std::filesystem::remove_all(base);
  }
}

}  // namespace
}  // namespace ovallab

namespace ovallab {
namespace {

// Run::tile (ovallab-gui --tile): the copies go on from the tile's step, stage, phase and
// strains with the tile's stress (the protocol's control is intensive), and a tiled run, whose grains no scene builds, is never saved
TEST(TiledRun, GoesOnAsTheTileAndIsNeverSaved) {
  const Scene scene = load_scene(OVALLAB_TESTDATA "/tiny.toml");
  ovallab::Run a(scene), b(scene);
  const auto shearing = [](const ovallab::Run& r) {
    const Stage* s = r.protocol().stage();
    return s && s->is<CyclicShearStage>() && r.protocol().state().started;
  };
  while (!shearing(a)) a.step(), b.step();
  for (int k = 0; k < 300; ++k) a.step(), b.step();
  b.tile(2, 3);
  EXPECT_TRUE(b.tiled());
  ASSERT_EQ(b.sim().particles().size(), 6 * a.sim().particles().size());
  // against the tile evaluated afresh at its own positions, as the copies are (Tiling tests)
  a.tile(1, 1);
  for (int k = 0; k < 100; ++k) a.step(), b.step();
  EXPECT_EQ(b.sim().step_count(), a.sim().step_count());
  EXPECT_EQ(b.protocol().phase_label(), a.protocol().phase_label());
  const SeriesRow ra = a.protocol().measure(), rb = b.protocol().measure();
  EXPECT_NEAR(rb.eps_1, ra.eps_1, 1e-12);
  EXPECT_NEAR(rb.p_Pa, ra.p_Pa, 1e-6 * ra.p_Pa);
  EXPECT_NEAR(rb.q_Pa, ra.q_Pa, 1e-6 * ra.p_Pa);
  EXPECT_EQ(rb.n_contacts, 6 * ra.n_contacts);
  // the shear and the strain axis count from the stage's cell, tiled with it
  EXPECT_NEAR(rb.gamma_xy, ra.gamma_xy, 1e-12);
  EXPECT_NEAR(rb.strain_axis_deg, ra.strain_axis_deg, 1e-9);
  const std::string dir = test::scratch("run_tiled_save").string();
  EXPECT_THROW(b.save(dir), Error);
  EXPECT_FALSE(std::filesystem::exists(dir + "/checkpoint.bin"));
  EXPECT_EQ(tile_counts("42x12"), std::make_pair(42, 12));
  EXPECT_EQ(tile_counts("7"), std::make_pair(7, 7));
  for (const char* bad : {"0", "3y2", "2x", "1025", "x3", "2x3x4"}) EXPECT_THROW(tile_counts(bad), Error) << bad;
}

// The shear of disks with rolling resistance (and its dashpot): over the shear stage the
// boundary work is what the springs gained, the motion, friction, local damping and the
// rolling law took (cap times plastic rotation, its dashpot, released springs), and without the
// rolling term the budget would be off by far more than it is.
TEST(Energy, BudgetWithRollingResistanceCloses) {
  const Scene scene = load_scene(OVALLAB_TESTDATA "/tiny.toml",
                                 {"sample.aspect_ratio=1", "material.contact_law=\"rolling\"", "material.rolling_friction=0.3",
                                  "material.rolling_damping=0.3", "stage.2.amplitude=0.004"});
  ovallab::Run run(scene);
  while (run.protocol().state().stage == 0) run.step();
  const EnergyBudget a = run.sim().energy();
  // the residual over the work so far, sampled every 100 steps once the shear did a tenth of its
  // first thousand steps' work (before, a ratio of small numbers)
  std::vector<std::pair<double, double>> so_far;  // work, residual
  EnergyBudget b = a;
  while (!run.done()) {
    run.step();
    if (run.sim().step_count() % 100 != 0 && !run.done()) continue;
    b = run.sim().energy();
    const double work = b.boundary_work_J - a.boundary_work_J;
    so_far.emplace_back(work, work - (b.elastic_J - a.elastic_J) - (b.kinetic_J - a.kinetic_J) - (b.dissipated_J() - a.dissipated_J()));
  }
  double worst = 0;
  for (const auto& [w, r] : so_far)
    if (w > 0.1 * so_far.back().first) worst = std::max(worst, std::fabs(r / w));
  const double work = b.boundary_work_J - a.boundary_work_J, rolled = b.rolling_J - a.rolling_J;
  ASSERT_GT(work, 0.0);
  EXPECT_GT(rolled, 0.05 * (b.dissipated_J() - a.dissipated_J())) << "the shear rolls";
  // measured: work 0.21 J, rolling 0.053 of 0.255 J dissipated, residual at most 2.6e-4
  EXPECT_LT(worst, 2e-3) << "the shear's residual over its work";
  EXPECT_GT(rolled / work, 5 * worst) << "without the rolling term the budget would not close";
}

// A rolling law's checkpoint carries its rolling springs and its dissipation: a run stopped in
// the shear and resumed has the bits of one that never stopped; a scene of another law is refused.
TEST(Protocol, RollingCheckpointResumesToTheSameBits) {
  const Scene scene = load_scene(OVALLAB_TESTDATA "/tiny.toml",
                                 {"sample.aspect_ratio=1", "material.contact_law=\"rolling\"", "material.rolling_friction=0.2"});
  const auto base = std::filesystem::temp_directory_path() / ("ovallab_rolling_resume_" + std::to_string(::getpid()));
  std::filesystem::remove_all(base);
  std::int64_t stop = 0;
  {
    ovallab::Run a(scene, (base / "a").string());
    while (a.protocol().state().stage == 0) a.step();
    for (int k = 0; k < 500; ++k) a.step();
    stop = a.sim().step_count();
    a.write_checkpoint();
  }
  ovallab::Run whole(scene);
  while (whole.sim().step_count() < stop + 700) whole.step();
  std::unique_ptr<ovallab::Run> b = ovallab::Run::resume((base / "a").string());
  ASSERT_EQ(b->sim().data().pairs.slots, 3) << "the rolling law's springs and its dashpot's moment";
  while (b->sim().step_count() < stop + 700) b->step();
  EXPECT_EQ(state_hash(b->sim()), state_hash(whole.sim()));
  EXPECT_EQ(b->sim().data().pairs.history, whole.sim().data().pairs.history);
  EXPECT_EQ(b->sim().energy().rolling_J, whole.sim().energy().rolling_J);
  EXPECT_GT(whole.sim().energy().rolling_J, 0.0);
  b.reset();
  // restored into an engine of the linear law, the saved state is refused with the cause
  Simulation linear = build_simulation(load_scene(OVALLAB_TESTDATA "/tiny.toml", {"sample.aspect_ratio=1"}));
  const Checkpoint c = read_checkpoint((base / "a").string(), linear.particles(), nullptr);
  try {
    linear.restore(c.engine);
    ADD_FAILURE() << "a rolling state restored under the linear law";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("keep 3 doubles of history each"), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(base);
}

}  // namespace
}  // namespace ovallab

namespace ovallab {
namespace {

// A contact dashpot of every damping ratio the schema allows prepares and shears a sample with its
// budget closed (issue 34: at zeta 0.3 the dashpot's force, c vn, moved the stress by c / dt per
// unit of a strain step, eleven times the springs' kn; the servo's gain, from kn alone, overshot
// every step and the stress swung between 0.7 and 26 kPa; and the dashpot's energy, counted with
// the half-step-old velocity, read 40 % more than it took)
TEST(Protocol, DashpotAtEveryRatioPreparesAndShearsWithItsBudgetClosed) {
  for (const char* zeta : {"0.05", "0.3", "0.9", "0.99"}) {
    SCOPED_TRACE(std::string("zeta ") + zeta);
    const Scene scene = load_scene(OVALLAB_TESTDATA "/tiny.toml",
                                   {"material.damping=\"dashpot\"", std::string("material.damping_coefficient=") + zeta});
    ovallab::Run run(scene);
    double worst = 0.0;
    std::int64_t steps = 0;
    while (!run.done() && steps < 2000000) {
      run.step();
      ++steps;
      if (steps % 500 == 0) worst = std::max(worst, std::fabs(run.sim().energy().residual_fraction()));
    }
    ASSERT_TRUE(run.done()) << "the protocol ends (" << steps << " steps)";
    EXPECT_GT(run.sim().energy().dashpot_J, 0.0);
    EXPECT_LT(worst, 0.01) << "the budget closes within 1 % all along";
  }
}

}  // namespace
}  // namespace ovallab
