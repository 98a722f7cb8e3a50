// The Hertz-Mindlin law (laws/hertz_mindlin.h) against closed forms: the duration and peak
// overlap of a head-on Hertz impact, energy kept without damping (an impact and a packing),
// Mindlin's tangential stiffness 8 G* a with its Coulomb cap, and the tangential force scaled
// with the contact radius as the contact unloads (held as it reloads).
#include <gtest/gtest.h>

#include <cmath>

#include "helpers.h"

namespace ovallab {
namespace {

Material hertz(double mu = 0.0) {
  Material m = test::frictionless_undamped();
  m.contact_law = HertzMindlin::kName;
  m.friction = mu;
  return m;
}

double e_star() { return HertzMindlin::e_star(HertzMindlin::Params{}); }
double g_star() { return HertzMindlin::g_star(HertzMindlin::Params{}); }

// Two disks of radius R head-on at relative speed v0: R* = R / 2, m* = m / 2; the peak overlap
// (15 m* v0^2 / (16 E* sqrt(R*)))^(2/5) and the duration 2.9432 delta_max / v0 (Johnson 1985,
// 11.2), the 3D sphere's formulas as the law uses them on a grain of unit thickness
TEST(HertzMindlin, HeadOnImpactHasHertzsDurationAndPeakOverlap) {
  const double R = 2e-3, v0 = 0.05, L = 1.0;
  const OvalShape disk = OvalShape::make(R, R);
  Sample s = test::hand_sample(L, {disk, disk}, {{0.5 - R - 1e-7, 0.5, 0}, {0.5 + R + 1e-7, 0.5, 0}});
  s.state.vx[0] = 0.5 * v0;
  s.state.vx[1] = -0.5 * v0;
  const double m_eff = 0.5 * s.particles.mass_kg[0], R_eff = 0.5 * R;
  const double delta_max = std::pow(15.0 * m_eff * v0 * v0 / (16.0 * e_star() * std::sqrt(R_eff)), 0.4);
  const double duration = 2.9432 * delta_max / v0;
  EngineOptions o;
  o.dt_s = duration / 2000.0;
  Simulation sim(std::move(s.particles), std::move(s.state), s.cell, hertz(), o);
  double peak = 0.0;
  int in_contact = 0;
  bool started = false;
  const double e0 = sim.energy().kinetic_J;
  double worst = 0.0;
  for (int k = 0; k < 1000000; ++k) {
    sim.step();
    const PairList c = sim.contacts();
    const bool touching = sim.stress().n_contacts > 0;
    if (touching) {
      started = true;
      ++in_contact;
      peak = std::max(peak, c.overlap[0]);
      // while in contact the stored Hertz energy (2/5) fn delta and the kinetic energy add up to what came in
      worst = std::max(worst, std::fabs(sim.energy().residual_J()) / e0);
    } else if (started) {
      break;
    }
  }
  EXPECT_NEAR(peak / delta_max, 1.0, 2e-3);
  EXPECT_NEAR(in_contact * o.dt_s / duration, 1.0, 2e-3);
  EXPECT_NEAR((sim.state().vx[1] - sim.state().vx[0]) / v0, 1.0, 1e-4) << "no damping: elastic";
  EXPECT_LT(worst, 1e-3);
}

// A packing without friction or damping in a fixed cell keeps its energy: the Hertz springs'
// (2/5) fn delta at t and the kinetic energy of the velocities at t (the mean of the leapfrog's
// half steps on either side); the budget's kinetic energy is the half step's, half a step off.
// For disks and ovals: R* from the grains' sqrt(a b) (with the radii of the arcs that touch,
// 1.2 % was lost at AR 1.43, the force jumping where the arcs meet)
TEST(HertzMindlin, EnergyIsKeptWithoutDamping) {
  for (const double ar : {1.0, 1.43, 1.67}) {
  SCOPED_TRACE(::testing::Message() << "AR " << ar);
  const Simulation packed = test::dense_packing(8, 8, ar, 1e5);
  EngineOptions o;
  o.dt_s = 1e-7;
  o.force_unstable_dt = true;
  Simulation sim(packed.particles(), packed.state(), packed.cell(), hertz(), o);
  sim.set_control(BoundaryControl{});
  Random rng(5);
  sim.edit_state([&](ParticleState& st) {
    for (std::size_t p = 0; p < st.size(); ++p) st.vx[p] = 0.05 * rng.uniform(-1, 1), st.vy[p] = 0.05 * rng.uniform(-1, 1);
  });
  const auto energy_now = [&] {
    const ParticleState before = sim.state();
    const double U = sim.energy().elastic_J;  // the springs at t
    sim.step();
    return U + test::midstep_kinetic_J(sim, before, sim.state());
  };
  const double e0 = energy_now();
  double worst = 0.0;
  for (int k = 0; k < 50; ++k) {
    sim.run(199);
    worst = std::max(worst, std::fabs(energy_now() / e0 - 1.0));
  }
  EXPECT_GT(sim.stress().n_contacts, 50);
  EXPECT_GT(sim.energy().elastic_J, 0.1 * e0) << "the springs hold a good part of it";
  EXPECT_LT(worst, 1e-4);
  }
}

// A disk pressed on another at a fixed overlap and dragged sideways: the tangential force grows
// with Mindlin's slope 8 G* a (a = sqrt(R* delta)) to the cap mu fn; then the overlap is halved
// with the drag stopped (the contact unloads): the force scales with a, to ft sqrt(1/2); pressed
// back to the first overlap, it stays (a spring is not wound up by reloading)
TEST(HertzMindlin, TangentialSpringLoadsWithMindlinsSlopeAndUnloadsWithTheContactRadius) {
  const double R = 2e-3, delta0 = 4e-6, mu = 0.5;
  const OvalShape disk = OvalShape::make(R, R);
  // so heavy that their contact force moves them by nothing: only the prescribed motion acts
  Sample s = test::hand_sample(1.0, {disk, disk}, {{0.5, 0.5, 0}, {0.5, 0.5 + 2 * R - delta0, 0}}, 1e12);
  EngineOptions o;
  o.dt_s = 1e-7;
  Simulation sim(std::move(s.particles), std::move(s.state), s.cell, hertz(mu), o);
  const double R_eff = 0.5 * R, a0 = std::sqrt(R_eff * delta0);
  const double kt = 8.0 * g_star() * a0, fn0 = 4.0 / 3.0 * e_star() * a0 * delta0;
  const double u = 1e-3;  // m/s
  const auto drag = [&](double vx, double vy) {
    sim.edit_state([&](ParticleState& st) {
      st.vx[0] = st.vy[0] = st.omega[0] = 0.0;
      st.vx[1] = vx, st.vy[1] = vy, st.omega[1] = 0.0;
    });
    sim.step();
    return sim.contacts();
  };
  // n = (0, 1), t = (-1, 0): dragging along +x loads ft > 0
  int k = 0;
  double ft = 0.0;
  for (; k < 400; ++k) {
    const PairList c = drag(u, 0.0);
    ft = c.ft[0];
    EXPECT_NEAR(c.fn[0], fn0, 1e-6 * fn0);
    EXPECT_NEAR(ft, kt * u * o.dt_s * (k + 1), 1e-6 * kt * u * o.dt_s * (k + 1)) << "step " << k;
    EXPECT_FALSE(c.sliding[0]);
  }
  ASSERT_LT(ft, mu * fn0);
  // unload: the top grain moves along the normal until the overlap is half, no tangential motion
  const double up = 0.5 * delta0 / 100.0 / o.dt_s;  // in 100 steps
  double fn_half = 0.0;
  for (int q = 0; q < 100; ++q) {
    const PairList c = sim.contacts();
    fn_half = drag(up * c.nx[0], up * c.ny[0]).fn[0];
  }
  const PairList half = sim.contacts();
  const double a_half = std::sqrt(R_eff * half.overlap[0]);
  EXPECT_NEAR(half.overlap[0] / delta0, 0.5, 1e-3);
  EXPECT_NEAR(half.ft[0] / ft, a_half / a0, 1e-6) << "scaled with the contact radius";
  EXPECT_NEAR(half.ft[0] / ft, std::sqrt(0.5), 2e-3);
  // reload to delta0: the force is held
  for (int q = 0; q < 100; ++q) {
    const PairList c = sim.contacts();
    drag(-up * c.nx[0], -up * c.ny[0]);
  }
  const PairList back = sim.contacts();
  EXPECT_NEAR(back.overlap[0] / delta0, 1.0, 1e-3);
  EXPECT_NEAR(back.ft[0], half.ft[0], 1e-9 * ft) << "reloading winds nothing up";
  EXPECT_GT(fn_half, 0.0);
  // drag on: Mindlin's slope again, up to the cap, then sliding at mu fn
  bool slid = false;
  for (int q = 0; q < 20000 && !slid; ++q) {
    const PairList c = drag(u, 0.0);
    if (c.sliding[0]) {
      slid = true;
      EXPECT_NEAR(c.ft[0], mu * c.fn[0], 1e-12 * c.fn[0]);
    }
  }
  EXPECT_TRUE(slid);
}

// The law's stiffness for the critical step: at critical_overlap a of the grain's largest arc,
// max(2 E* a_c, 8 G* a_c), a_c = sqrt(R delta): a stiffer material has a shorter step
TEST(HertzMindlin, CriticalStepFollowsTheMaterial) {
  ParticleTable t;
  t.add(OvalShape::make(2e-3, 2e-3 / 1.43), 2650, 1.0);
  Material soft = hertz(), stiff = hertz();
  stiff.params<HertzMindlin>().youngs_modulus_Pa = 100.0 * soft.params<HertzMindlin>().youngs_modulus_Pa;
  const CriticalStep a = critical_time_step(t, soft), b = critical_time_step(t, stiff);
  EXPECT_NEAR(a.dt_s / b.dt_s, 10.0, 1e-9);  // sqrt(m / k), k proportional to E
  const GrainGeometry& g = t.geometry[0];
  const double R = std::sqrt(2e-3 * 2e-3 / 1.43);  // sqrt(a b)
  EXPECT_NEAR(HertzMindlin::grain_radius(g), R, 1e-15);
  const double ac = std::sqrt(0.5 * R * 0.01 * g.bounding_radius);
  const double k = std::max(2.0 * e_star() * ac, 8.0 * g_star() * ac);
  EXPECT_NEAR(a.translation_s, std::sqrt(t.mass_kg[0] / k), 1e-12 * a.translation_s);
}

}  // namespace
}  // namespace ovallab
