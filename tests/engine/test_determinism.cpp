// Same bits for 1 and 2 threads, and run to run.
#include <gtest/gtest.h>

#include <cstring>

#include "helpers.h"

namespace ovallab {
namespace {

std::uint64_t hash_state(const Simulation& sim) {
  // FNV-1a over the bits of every state array and the cell
  std::uint64_t h = 1469598103934665603ull;
  auto mix = [&](const void* data, std::size_t bytes) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t k = 0; k < bytes; ++k) h = (h ^ p[k]) * 1099511628211ull;
  };
  const auto& s = sim.state();
  for (const auto* v : {&s.sx, &s.sy, &s.theta, &s.vx, &s.vy, &s.omega, &s.fx, &s.fy, &s.torque})
    mix(v->data(), v->size() * sizeof(double));
  mix(sim.cell().H.data(), 4 * sizeof(double));
  mix(sim.pairs().ft.data(), sim.pairs().ft.size() * sizeof(double));
  return h;
}

std::uint64_t sheared_run(int threads) {
  Simulation sim = test::compressing(24, 24, 1.67, 1e5, threads, 42, 0.5, 3e-5);
  sim.run(24000);
  BoundaryControl c = sim.control();
  c.y = AxisControl::strain(2e-6);
  sim.set_control(c);
  sim.run(3000);
  EXPECT_GT(sim.stress().n_contacts, 500);
  return hash_state(sim);
}

TEST(Determinism, SameBitsForOneAndTwoThreadsAndRunToRun) {
  const std::uint64_t one = sheared_run(1);
  EXPECT_EQ(sheared_run(2), one);
  EXPECT_EQ(sheared_run(1), one);
}

}  // namespace
}  // namespace ovallab
