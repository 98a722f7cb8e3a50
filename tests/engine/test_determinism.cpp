// The same bits for 1, 2 and 4 threads, run to run, and against a pinned hash (as Box2D's
// determinism test pins one). The packing is large enough that the pool splits both passes:
// 4096 grains are four chunks of the grain pass and about ten of the pair pass.
#include <gtest/gtest.h>

#include <cstring>

#include "helpers.h"

namespace ovallab {
namespace {

std::uint64_t hash_state(const Simulation& sim) {
  // FNV-1a over the bits of every state array, the cell and the tangential forces
  std::uint64_t h = 1469598103934665603ull;
  auto mix = [&](const void* data, std::size_t bytes) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t k = 0; k < bytes; ++k) h = (h ^ p[k]) * 1099511628211ull;
  };
  const auto& s = sim.state();
  for (const auto* v : {&s.sx, &s.sy, &s.theta, &s.vx, &s.vy, &s.omega, &s.fx, &s.fy, &s.torque})
    mix(v->data(), v->size() * sizeof(double));
  mix(sim.cell().H.data(), 4 * sizeof(double));
  mix(sim.contacts().ft.data(), sim.contacts().ft.size() * sizeof(double));
  const Eigen::Matrix2d sigma = sim.stress().sigma;
  mix(sigma.data(), 4 * sizeof(double));
  return h;
}

struct Result {
  std::uint64_t hash;
  ThreadPool::Stats pool;
  std::int64_t contacts;
  std::size_t pairs;
};

Result sheared_run(int threads) {
  Simulation sim = test::compressing(64, 64, 1.67, 1e5, threads, 42, 0.5, 1e-4);
  sim.run(10000);
  BoundaryControl c = sim.control();
  c.y = AxisControl::strain(2e-6);
  sim.set_control(c);
  sim.run(600);
  return {hash_state(sim), sim.pool_stats(), sim.stress().n_contacts, sim.contacts().size()};
}

// the pinned hash of the 4096-grain run: a change here is a change of the engine's bits, to be
// made on purpose and said in the commit
constexpr std::uint64_t kPinned = 0xa9f62ab8a85f1b2bull;

TEST(Determinism, SameBitsForOneTwoAndFourThreadsRunToRunAndPinned) {
  const Result one = sheared_run(1);
  // dense (Z near 4), and enough pairs for four chunks of the pair pass per split
  ASSERT_GT(one.contacts, 7000);
  ASSERT_GT(one.pairs, 4 * kStressChunk);
  EXPECT_EQ(one.pool.split_loops, 0u);
  for (int threads : {2, 4}) {
    const Result r = sheared_run(threads);
    EXPECT_EQ(r.hash, one.hash) << threads << " threads";
    // the pool did split, and every thread ran ranges of it
    EXPECT_GT(r.pool.split_loops, r.pool.loops / 2) << threads << " threads";
    ASSERT_EQ(r.pool.ranges_by_thread.size(), static_cast<std::size_t>(threads));
    for (int t = 0; t < threads; ++t) EXPECT_GT(r.pool.ranges_by_thread[t], r.pool.split_loops / 2) << "thread " << t;
  }
  EXPECT_EQ(sheared_run(1).hash, one.hash);
  EXPECT_EQ(one.hash, kPinned) << std::hex << "hash 0x" << one.hash;
}

// every law on one lane and on the widest lanes, at 1, 2 and 4 threads: one hash (the pinned test
// above runs the linear law on the best lanes only)
TEST(Determinism, EveryLawHasOneHashOnScalarAndWidestLanesAtOneTwoAndFourThreads) {
  Simulation base = test::compressing(64, 64, 1.67, 1e5, 1, 42, 0.5, 1e-4);
  base.run(10000);
  const std::string widest = lane_targets().front();
  ASSERT_NE(widest, "scalar") << "a vector target to compare with";
  for (const char* law : {"linear", "rolling", "hertz_mindlin"}) {
    Material m = base.material();
    m.contact_law = law;
    m.params<RollingResistance>() = {0.1, 0.0};  // the default, undamped rolling spring
    std::uint64_t first = 0;
    for (const std::string& lanes : {std::string("scalar"), widest})
      for (int threads : {1, 2, 4}) {
        EngineOptions o;
        o.dt_s = base.dt();
        o.force_unstable_dt = true;  // a law of other stiffness, compared with itself
        o.threads = threads;
        o.lanes = lanes;
        Simulation sim(base.particles(), base.state(), base.cell(), m, o);
        BoundaryControl c = sim.control();
        c.y = AxisControl::strain(2e-6);
        sim.set_control(c);
        sim.run(300);
        ASSERT_GT(sim.stress().n_contacts, 7000) << law;
        const std::uint64_t h = hash_state(sim);
        if (!first) first = h;
        EXPECT_EQ(h, first) << law << ", " << lanes << ", " << threads << " threads";
      }
  }
}

}  // namespace
}  // namespace ovallab
