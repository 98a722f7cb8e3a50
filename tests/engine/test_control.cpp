// Boundary control: the stress servo and mixed control.
#include <gtest/gtest.h>

#include "helpers.h"

namespace ovallab {
namespace {

TEST(Servo, ReachesAndHoldsIsotropicStress) {
  Simulation sim = test::dense_packing(10, 10, 1.43, 1e5);
  for (int block = 0; block < 20; ++block) {
    sim.run(1000);
    const auto& s = sim.stress().sigma;
    EXPECT_NEAR(s(0, 0) / 1e5, 1.0, 0.005) << "block " << block;
    EXPECT_NEAR(s(1, 1) / 1e5, 1.0, 0.005) << "block " << block;
  }
}

TEST(Servo, MixedControlHoldsLateralStressWhileStrainingAxially) {
  Simulation sim = test::dense_packing(12, 12, 1.43, 1e5, 1, 5, 0.0);
  sim.set_friction(0.5);
  BoundaryControl c = sim.control();
  c.y = AxisControl::strain(2e-7);
  sim.set_control(c);
  const double eps0 = sim.strains().eps_yy;
  double worst = 0.0;
  for (int k = 0; k < 40000; ++k) {
    sim.step();
    if (k > 200) worst = std::max(worst, std::fabs(sim.stress().sigma(0, 0) / 1e5 - 1.0));
  }
  EXPECT_LT(worst, 0.01);
  // the axial strain is exactly the prescribed increments
  EXPECT_NEAR(sim.strains().eps_yy - eps0, 40000 * 2e-7, 1e-12);
  // and the sample is loaded: sigma_1 > sigma_2, q/p > 0
  EXPECT_GT(deviator_q(sim.stress().sigma), 0.0);
}

TEST(Servo, StrainIncrementIsCappedAndSigned) {
  AxisControl c = AxisControl::stress(1e5, 1e-5, 0.5);
  EXPECT_DOUBLE_EQ(axis_strain_increment(c, 0.0, 0.0), 1e-5);      // no contacts: compress
  EXPECT_DOUBLE_EQ(axis_strain_increment(c, 2e5, 0.0), -1e-5);     // over: extend
  EXPECT_DOUBLE_EQ(axis_strain_increment(c, 0.99e5, 1e9), 0.5 * 1e3 / 1e9);
  EXPECT_DOUBLE_EQ(axis_strain_increment(AxisControl::strain(2e-7), 5.0, 1.0), 2e-7);
}

}  // namespace
}  // namespace ovallab
