// A general (sheared) cell against the rectangular one it equals: the force loop and the
// integrator take a shortcut for rectangular cells, and this checks the general path.
#include <gtest/gtest.h>

#include <cmath>

#include "helpers.h"

namespace ovallab {
namespace {

// The columns (Lx, 0) and (Lx, Ly) span the same lattice of images as (Lx, 0) and (0, Ly):
// one periodic assembly, described in a sheared cell
Simulation in_cell(const Simulation& from, const Eigen::Matrix2d& H) {
  ParticleState st = from.state();
  const Eigen::Matrix2d to_new = H.inverse() * from.cell().H;
  for (std::size_t p = 0; p < st.size(); ++p) {
    const Eigen::Vector2d s = to_new * Eigen::Vector2d(st.sx[p], st.sy[p]);
    st.sx[p] = s.x();
    st.sy[p] = s.y();
  }
  PeriodicCell cell = from.cell();
  cell.set(H);
  cell.L.setZero();
  Simulation sim(from.particles(), st, cell, from.material(), EngineOptions{});
  sim.set_friction(0.5);
  return sim;
}

TEST(ShearedCell, SameAssemblyInASkewCellGivesTheSameForcesAndStress) {
  const Simulation packed = test::dense_packing(16, 16, 1.43, 1e5, 1, 7, 0.5);
  const Eigen::Matrix2d R = packed.cell().H;
  ASSERT_TRUE(packed.cell().is_diagonal());
  Eigen::Matrix2d S = R;
  S(0, 1) = R(0, 0);  // second column (Lx, Ly)
  Simulation a = in_cell(packed, R), b = in_cell(packed, S);
  // strain both the same way: (I - E) H keeps the two cells one lattice
  BoundaryControl c;
  c.x = AxisControl::strain(-1e-6);
  c.y = AxisControl::strain(2e-6);
  a.set_control(c);
  b.set_control(c);
  a.run(300);
  b.run(300);
  a.evaluate();
  b.evaluate();
  ASSERT_FALSE(b.cell().is_diagonal());
  ASSERT_GT(a.stress().n_contacts, 300);
  EXPECT_EQ(a.stress().n_contacts, b.stress().n_contacts);
  const double p = mean_stress_p(a.stress().sigma);
  for (int k = 0; k < 4; ++k)
    EXPECT_NEAR(a.stress().sigma(k / 2, k % 2), b.stress().sigma(k / 2, k % 2), 1e-9 * p) << k;
  const double f_mean = a.stress().sum_fn / static_cast<double>(a.stress().n_contacts);
  double worst = 0.0;
  for (std::size_t g = 0; g < a.state().size(); ++g) {
    EXPECT_EQ(a.state().n_contacts[g], b.state().n_contacts[g]) << "grain " << g;
    worst = std::max({worst, std::fabs(a.state().fx[g] - b.state().fx[g]),
                      std::fabs(a.state().fy[g] - b.state().fy[g])});
  }
  EXPECT_LT(worst, 1e-8 * f_mean);
}

}  // namespace
}  // namespace ovallab
