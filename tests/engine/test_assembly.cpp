// Whole assemblies: energy conservation, invariance under periodic translation, narrow cells.
#include <gtest/gtest.h>

#include <cmath>

#include "helpers.h"

namespace ovallab {
namespace {

TEST(Assembly, DenseFrictionlessUndampedAssemblyConservesEnergy) {
  Simulation sim = test::dense_packing(8, 8, 1.43, 1e5);
  ASSERT_GT(coordination(sim.state(), sim.stress().n_contacts).Z, 3.0);
  // freeze the cell, remove friction and damping, stir the grains
  BoundaryControl fixed;
  sim.set_control(fixed);
  sim.set_friction(0.0);
  sim.set_damping(DampingMode::None, 0.0);
  // leapfrog energy error is O((omega dt)^2): a tenth of the paper's step keeps it small
  sim.set_time_step(1e-7);
  Random rng(3);
  sim.edit_state([&](ParticleState& st) {
    for (std::size_t p = 0; p < st.size(); ++p) {
      st.vx[p] = rng.uniform(-1, 1) * 0.1;
      st.vy[p] = rng.uniform(-1, 1) * 0.1;
      st.omega[p] = rng.uniform(-1, 1) * 20.0;
    }
  });
  // energy at full steps: E = U(t) + K with K from v(t) ~ (v(t - dt/2) + v(t + dt/2)) / 2
  auto energy_now = [&] {
    const ParticleState before = sim.state();
    const double U = elastic_energy(sim.contacts(), sim.material().kn_N_m, 0.0);  // the overlaps at t
    sim.step();  // on to t + dt
    return U + test::midstep_kinetic_J(sim, before, sim.state());
  };
  const double e0 = energy_now();
  double worst = 0.0;
  for (int block = 0; block < 100; ++block) {
    sim.run(999);
    worst = std::max(worst, std::fabs(energy_now() / e0 - 1.0));
  }
  EXPECT_LT(worst, 1e-4);
  EXPECT_GT(sim.stress().n_contacts, 50);
}

TEST(Assembly, PeriodicTranslationChangesNoForce) {
  Simulation sim = test::dense_packing(6, 6, 1.67, 1e5);
  sim.evaluate();
  const ParticleState ref = sim.state();
  const auto n_ref = sim.stress().n_contacts;
  Random rng(11);
  for (int trial = 0; trial < 5; ++trial) {
    const Data saved = sim.save();
    Simulation& moved = sim;
    const double tx = rng.uniform(-3, 3), ty = rng.uniform(-3, 3);  // in cell lengths
    moved.edit_state([&](ParticleState& st) {
      for (std::size_t p = 0; p < st.size(); ++p) {
        st.sx[p] += tx;
        st.sy[p] += ty;
      }
    });
    EXPECT_EQ(moved.stress().n_contacts, n_ref);
    for (std::size_t p = 0; p < ref.size(); ++p) {
      const double scale = 1e-9 * (std::fabs(ref.fx[p]) + std::fabs(ref.fy[p]) + 1.0);
      ASSERT_NEAR(moved.state().fx[p], ref.fx[p], scale) << "grain " << p;
      ASSERT_NEAR(moved.state().fy[p], ref.fy[p], scale) << "grain " << p;
      ASSERT_NEAR(moved.state().torque[p], ref.torque[p], 1e-9 * (std::fabs(ref.torque[p]) + 1e-3));
    }
    sim.restore(saved);
  }
}

TEST(Assembly, CellThreeGrainsWideFindsEveryContact) {
  Simulation sim = test::dense_packing(3, 3, 1.25, 1e5);
  sim.evaluate();
  const auto& pr = sim.contacts();
  const auto& st = sim.state();
  const Eigen::Matrix2d H = sim.cell().H;
  // brute force over all pairs and the 5x5 nearest images
  std::int64_t brute = 0;
  for (std::size_t i = 0; i < st.size(); ++i)
    for (std::size_t j = i + 1; j < st.size(); ++j)
      for (int kx = -2; kx <= 2; ++kx)
        for (int ky = -2; ky <= 2; ++ky) {
          const Eigen::Vector2d l = H * Eigen::Vector2d(st.sx[j] + kx - st.sx[i], st.sy[j] + ky - st.sy[i]);
          const auto& gi = sim.particles().geometry[i];
          const auto& gj = sim.particles().geometry[j];
          const ContactGeometry g = oval_contact(gi, st.cos_theta[i], st.sin_theta[i], gj,
                                                 st.cos_theta[j], st.sin_theta[j], l.x(), l.y());
          brute += g.overlap > 0;
        }
  EXPECT_EQ(sim.stress().n_contacts, brute);
  EXPECT_GT(brute, 9);
  // some contacts cross the boundary
  int across = 0;
  for (std::size_t e = 0; e < pr.size(); ++e) across += pr.touching[e] && (pr.kx[e] != 0 || pr.ky[e] != 0);
  EXPECT_GT(across, 0);
  EXPECT_LE(sim.neighbour_stats().bins_x, 2u);
}

}  // namespace
}  // namespace ovallab

namespace ovallab {
namespace {

TEST(Assembly, RememberedArcPairsGiveTheExhaustiveContact) {
  // after many steps of shear with arc hints, every contact equals a full scan of its arcs
  Simulation sim = test::dense_packing(10, 10, 1.67, 1e5, 1, 9, 0.5);
  BoundaryControl c = sim.control();
  c.y = AxisControl::strain(2e-6);
  sim.set_control(c);
  sim.run(3000);
  // the contacts of the last evaluation, at the current positions, pair by pair
  const auto& pr = sim.contacts();
  const auto& st = sim.state();
  int checked = 0;
  for (std::size_t e = 0; e < pr.size(); ++e) {
    const int i = pr.i[e], j = pr.j[e];
    const ContactGeometry g = oval_contact<true>(sim.particles().geometry[i], st.cos_theta[i], st.sin_theta[i],
                                                 sim.particles().geometry[j], st.cos_theta[j], st.sin_theta[j],
                                                 pr.lx[e], pr.ly[e]);
    ASSERT_EQ(pr.touching[e] != 0, g.overlap > 0) << "pair " << e;
    if (!pr.touching[e]) continue;
    ASSERT_DOUBLE_EQ(pr.overlap[e], g.overlap) << "pair " << e;
    ASSERT_DOUBLE_EQ(pr.nx[e], g.nx) << "pair " << e;
    ++checked;
  }
  EXPECT_GT(checked, 100);
}

}  // namespace
}  // namespace ovallab

namespace ovallab {
namespace {

TEST(Assembly, TurnedOrientationStaysWithTheta) {
  // cos/sin of theta are turned step by step, not recomputed: they must stay unit and agree
  // with the accumulated angle
  Simulation sim = test::dense_packing(8, 8, 1.43, 1e5, 1, 4, 0.5);
  sim.edit_state([](ParticleState& st) {
    for (std::size_t p = 0; p < st.size(); ++p) st.omega[p] = (p % 2 ? 1.0 : -1.0) * (5.0 + p);  // large spins too
  });
  sim.set_damping(DampingMode::None, 0.0);
  sim.run(2000);
  const ParticleState st = sim.state();
  double worst = 0.0, spun = 0.0;
  for (std::size_t p = 0; p < st.size(); ++p) {
    worst = std::max({worst, std::fabs(st.cos_theta[p] - std::cos(st.theta[p])),
                      std::fabs(st.sin_theta[p] - std::sin(st.theta[p])),
                      std::fabs(std::hypot(st.cos_theta[p], st.sin_theta[p]) - 1.0)});
    spun = std::max(spun, std::fabs(st.theta[p]));
  }
  // both carry the round-off of their own sums: a random walk of ~1e-16 per step
  EXPECT_LT(worst, 1e-10);
  EXPECT_GT(spun, 1e-3);
}

}  // namespace
}  // namespace ovallab
