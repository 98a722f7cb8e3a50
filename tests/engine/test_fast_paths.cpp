// Each shortcut the engine takes (EngineOptions::fast_paths) against the general path it
// replaces: the rectangular cell's dropped terms give the same bits; the disk-disk contact
// gives the four-arc contact's forces to round-off.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "helpers.h"
#include "ovallab/engine/packing.h"

namespace ovallab {
namespace {

Simulation copy_of(const Simulation& sim, bool fast_paths, bool vector_kernels = true, bool energy_budget = true,
                   double friction = 0.5) {
  EngineOptions o;
  o.dt_s = sim.dt();
  o.fast_paths = fast_paths;
  o.vector_kernels = vector_kernels;
  o.energy_budget = energy_budget;
  Simulation s(sim.particles(), sim.state(), sim.cell(), sim.material(), o);
  PackingSpec spec;
  start_biaxial_shear(s, spec, friction, 2e-6);  // sheared: y strained, x at 100 kPa
  return s;
}

// the same bits, signed zeros included (EXPECT_EQ on doubles holds -0.0 == +0.0)
::testing::AssertionResult same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return ::testing::AssertionFailure() << "sizes " << a.size() << " and " << b.size();
  for (std::size_t k = 0; k < a.size(); ++k)
    if (std::memcmp(&a[k], &b[k], sizeof(double)) != 0)
      return ::testing::AssertionFailure() << "entry " << k << ": " << a[k] << " and " << b[k];
  return ::testing::AssertionSuccess();
}

// every array of the state, the pairs and the cell, and the energy budget: the same bits (the
// forces and velocities to the sign of a zero)
void expect_same_bits(const Simulation& fast, const Simulation& general) {
  const ParticleState &a = fast.state(), &b = general.state();
  EXPECT_TRUE(same_bits(a.fx, b.fx)) << "fx";
  EXPECT_TRUE(same_bits(a.fy, b.fy)) << "fy";
  EXPECT_TRUE(same_bits(a.torque, b.torque)) << "torque";
  EXPECT_TRUE(same_bits(a.vx, b.vx)) << "vx";
  EXPECT_TRUE(same_bits(a.vy, b.vy)) << "vy";
  EXPECT_TRUE(same_bits(a.omega, b.omega)) << "omega";
  EXPECT_TRUE(same_bits(fast.pairs().fn, general.pairs().fn)) << "fn";
  EXPECT_TRUE(same_bits(fast.pairs().ft, general.pairs().ft)) << "ft";
  EXPECT_EQ(a.sx, b.sx);
  EXPECT_EQ(a.sy, b.sy);
  EXPECT_EQ(a.theta, b.theta);
  EXPECT_EQ(a.cos_theta, b.cos_theta);
  EXPECT_EQ(a.sin_theta, b.sin_theta);
  EXPECT_EQ(a.n_contacts, b.n_contacts);
  const PairList &p = fast.pairs(), &q = general.pairs();
  EXPECT_EQ(p.i, q.i);
  EXPECT_EQ(p.j, q.j);
  EXPECT_EQ(p.overlap, q.overlap);
  EXPECT_EQ(p.nx, q.nx);
  EXPECT_EQ(p.ny, q.ny);
  // the AVX2 pair kernel keeps these in registers; pairs() computes them again when read
  EXPECT_EQ(p.lx, q.lx);
  EXPECT_EQ(p.ly, q.ly);
  EXPECT_EQ(p.cx, q.cx);
  EXPECT_EQ(p.cy, q.cy);
  EXPECT_EQ(p.sliding, q.sliding);
  EXPECT_EQ(fast.cell().H, general.cell().H);
  EXPECT_EQ(fast.strains().eps_xx, general.strains().eps_xx);
  EXPECT_EQ(fast.stress().sigma, general.stress().sigma);
  EXPECT_EQ(p.arcs, q.arcs);
  EXPECT_EQ(fast.energy().elastic_J, general.energy().elastic_J);
  EXPECT_EQ(fast.energy().friction_J, general.energy().friction_J);
  EXPECT_EQ(fast.energy().residual_J(), general.energy().residual_J());
}

TEST(FastPaths, RectangularCellShortcutKeepsEveryBit) {
  const Simulation packed = test::dense_packing(8, 8, 1.43, 1e5);
  Simulation fast = copy_of(packed, true), general = copy_of(packed, false);
  fast.run(3000);
  general.run(3000);
  ASSERT_GT(fast.stress().n_contacts, 50);
  ASSERT_GT(fast.stress().n_sliding, 0) << "friction is exercised";
  // each took its own branch in both passes, every step (an evaluation is a contact pass)
  EXPECT_EQ(fast.path_counts().general_passes, 0);
  EXPECT_GT(fast.path_counts().rectangular_passes, 2 * 3000);
  EXPECT_EQ(general.path_counts().rectangular_passes, 0);
  EXPECT_EQ(general.path_counts().general_passes, fast.path_counts().rectangular_passes);
  expect_same_bits(fast, general);
}

// The vector grain pass keeps the newest state in its rows and sums each grain's net force
// itself; the state's arrays and the forces follow only when they are read. Reading them
// after every step, or steering the run through the scalar grain pass for a while (global
// damping), changes no bit; a reference taken before run() follows it.
TEST(FastPaths, ReadingTheStateBetweenStepsChangesNoBit) {
  if (!vector_kernels_run()) {
    GTEST_SKIP() << "this processor has no AVX2: only the scalar loops run";
  }
  const Simulation packed = test::dense_packing(12, 24, 1.43, 1e5);
  Simulation lazy = copy_of(packed, true), read = copy_of(packed, true);
  const ParticleState& held = lazy.state();
  double seen = 0.0;
  for (int s = 0; s < 600; ++s) {
    read.step();
    seen += read.state().fx[s % read.state().size()] + read.state().sx[0] + read.pairs().fn[0];
    if (s == 200) read.set_damping(DampingMode::Global, 0.05);  // the scalar grain pass
    if (s == 300) read.set_damping(DampingMode::Local, 0.05);   // and back
  }
  lazy.run(201);
  lazy.set_damping(DampingMode::Global, 0.05);
  lazy.run(100);
  lazy.set_damping(DampingMode::Local, 0.05);
  lazy.run(299);
  EXPECT_TRUE(std::isfinite(seen));
  EXPECT_EQ(lazy.path_counts().vector_grain_passes, 500) << "the global damping's steps by the scalar pass";
  expect_same_bits(lazy, read);
  EXPECT_EQ(held.sx, read.state().sx) << "the reference follows run()";
  EXPECT_EQ(held.fx, read.state().fx);
}

// The AVX2 kernels (the pair pass, the grain pass) do each lane's operations in the scalar
// loops' order and add the chunks' sums in pair and grain order: the same bits, for ovals and
// disks, sheared (sliding, contacts opening and closing, new contacts searched) and
// frictionless, with the energy budget and without, in simple shear, and with grains spun
// fast enough to take sincos.
TEST(FastPaths, VectorKernelsKeepEveryBit) {
  if (!vector_kernels_run()) {
    GTEST_SKIP() << "this processor has no AVX2: only the scalar loops run";
  }
  const Simulation packed = test::dense_packing(12, 24, 1.43, 1e5);
  const Simulation disks = test::dense_packing(12, 24, 1.0, 1e5);
  const auto touching = [](const Simulation& s) {
    std::size_t n = 0;
    for (std::size_t e = 0; e < s.pairs().size(); ++e) n += s.pairs().fn[e] > 0.0;
    return n;
  };
  for (const Simulation* sample : {&packed, &disks}) {
  for (const bool budget : {true, false}) {
    for (const double friction : {0.5, 0.0}) {
      SCOPED_TRACE(::testing::Message() << (sample == &disks ? "disks" : "ovals") << ", energy budget " << budget
                                        << ", friction " << friction);
      Simulation vec = copy_of(*sample, true, true, budget, friction), scalar = copy_of(*sample, true, false, budget, friction);
      const std::size_t touching_before = touching(vec);
      vec.run(2000);
      scalar.run(2000);
      ASSERT_GT(vec.stress().n_contacts, 300);
      if (friction > 0) {
        ASSERT_GT(vec.stress().n_sliding, 0) << "friction is exercised";
      }
      EXPECT_NE(touching(vec), touching_before) << "contacts open and close";
      EXPECT_GT(vec.path_counts().vector_pair_passes, 2000) << "every contact pass by the kernel";
      EXPECT_EQ(vec.path_counts().vector_grain_passes, 2000) << "every grain pass by the kernel";
      EXPECT_EQ(scalar.path_counts().vector_pair_passes + scalar.path_counts().vector_grain_passes, 0);
      if (budget) {
        ASSERT_GT(vec.energy().local_damping_J, 0.0) << "the local damping is exercised";
      }
      EXPECT_EQ(vec.energy().local_damping_J, scalar.energy().local_damping_J);
      expect_same_bits(vec, scalar);
    }
  }
  }
  ASSERT_EQ(disks.particles().geometry[0].kind, ShapeKind::Disk) << "the disk kernel is exercised";
  {
    // simple shear: a cell that is no longer rectangular takes the kernels' general terms
    SCOPED_TRACE("simple shear");
    Simulation vec = copy_of(packed, true, true), scalar = copy_of(packed, true, false);
    for (Simulation* s : {&vec, &scalar}) {
      BoundaryControl c;
      c.x = AxisControl::strain(0.0);
      c.y = AxisControl::strain(0.0);
      c.shear_increment = 2e-6;
      s->set_control(c);
    }
    vec.run(2000);
    scalar.run(2000);
    ASSERT_GT(vec.cell().H(0, 1), 0.0) << "the cell is sheared";
    EXPECT_GT(vec.path_counts().general_passes, 2000);
    EXPECT_EQ(vec.path_counts().vector_grain_passes, 2000);
    expect_same_bits(vec, scalar);
  }
  // a few grains turning by more than 1e-3 rad a step: the turn's sincos, lane by lane
  Simulation vec = copy_of(packed, true, true), scalar = copy_of(packed, true, false);
  for (Simulation* s : {&vec, &scalar}) {
    s->edit_state([&](ParticleState& st) {
      for (std::size_t p = 5; p < st.size(); p += 37) st.omega[p] = 3e-3 / s->dt();
    });
  }
  vec.run(20);
  scalar.run(20);
  expect_same_bits(vec, scalar);
  EXPECT_EQ(vec.energy().local_damping_J, scalar.energy().local_damping_J);
}

TEST(FastPaths, DiskContactIsTheFourArcContactOfACircle) {
  const Simulation packed = test::dense_packing(8, 8, 1.0, 1e5);
  Simulation fast = copy_of(packed, true), general = copy_of(packed, false);
  ASSERT_EQ(fast.particles().geometry[0].kind, ShapeKind::Disk);
  ASSERT_EQ(general.particles().geometry[0].kind, ShapeKind::Oval) << "the general path is the four-arc contact";
  fast.evaluate();
  general.evaluate();
  ASSERT_EQ(fast.stress().n_contacts, general.stress().n_contacts);
  ASSERT_GT(fast.stress().n_contacts, 50);
  double fmax = 0;
  for (double f : fast.state().fx) fmax = std::max(fmax, std::fabs(f));
  for (std::size_t p = 0; p < fast.state().size(); ++p) {
    EXPECT_NEAR(fast.state().fx[p], general.state().fx[p], 1e-9 * fmax) << "grain " << p;
    EXPECT_NEAR(fast.state().fy[p], general.state().fy[p], 1e-9 * fmax) << "grain " << p;
    // torques come of the tangential forces alone (a circle's normal passes through its centre)
    EXPECT_NEAR(fast.state().torque[p], general.state().torque[p], 1e-9 * fmax * 3e-3) << "grain " << p;
  }
  EXPECT_NEAR(fast.stress().sigma(0, 0), general.stress().sigma(0, 0), 1e-9 * std::fabs(fast.stress().sigma(0, 0)));
  EXPECT_NEAR(fast.stress().sigma(1, 1), general.stress().sigma(1, 1), 1e-9 * std::fabs(fast.stress().sigma(1, 1)));
  // and sheared on, step by step, the two stay within round-off of each other for a while
  fast.run(500);
  general.run(500);
  EXPECT_NEAR(fast.stress().sigma(1, 1), general.stress().sigma(1, 1), 1e-6 * std::fabs(fast.stress().sigma(1, 1)));
}

}  // namespace
}  // namespace ovallab
