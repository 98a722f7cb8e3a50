// The fabric (fabric.h) against configurations with known answers: a square lattice, a single
// chain, aligned ovals, three contacts computed by hand; and the stress identity on a sheared
// packing, which ties the fabric's contacts to the engine's stress.
#include <gtest/gtest.h>

#include <cmath>

#include "helpers.h"
#include "ovallab/engine/fabric.h"

namespace ovallab {
namespace {

constexpr double kPi = 3.14159265358979323846;

// n x n disks of radius R in a square cell (lattice spacing 2R - dx along x, 2R - dy along y)
Simulation lattice(int nx, int ny, double R, double dx, double dy, double height = 0) {
  const double px = 2 * R - dx, py = 2 * R - dy;
  Sample s;
  Eigen::Matrix2d H = Eigen::Matrix2d::Zero();
  H(0, 0) = nx * px;
  H(1, 1) = height > 0 ? height : ny * py;
  s.cell.set(H);
  s.state.resize(static_cast<std::size_t>(nx * ny));
  for (int r = 0; r < ny; ++r)
    for (int c = 0; c < nx; ++c) {
      const auto p = static_cast<std::size_t>(r * nx + c);
      s.particles.add(OvalShape::make(R, R), 2650, 1.0);
      s.state.sx[p] = (c + 0.5) / nx;
      s.state.sy[p] = (r + 0.5) * py / H(1, 1);
    }
  return Simulation(std::move(s.particles), std::move(s.state), s.cell, test::frictionless_undamped(), EngineOptions{});
}

Fabric fabric(Simulation& sim) {
  sim.evaluate();
  return fabric_of(sim.contacts(), sim.particles(), sim.state());
}

TEST(Fabric, SquareLatticeIsIsotropicAndItsForcesAreNot) {
  // more overlap along x than y: the same normals, stronger horizontal forces
  const double R = 2e-3, dx = 4e-6, dy = 1e-6, kn = 1e8;
  Simulation sim = lattice(6, 6, R, dx, dy);
  const Fabric f = fabric(sim);
  ASSERT_EQ(f.all.contacts, 72);
  EXPECT_NEAR(f.all.phi(0, 0), 0.5, 1e-15);
  EXPECT_NEAR(f.all.phi(1, 1), 0.5, 1e-15);
  EXPECT_NEAR(f.all.phi(0, 1), 0.0, 1e-15);
  EXPECT_NEAR(f.all.c.a, 0.0, 1e-14);
  // f_n(theta) = f0 (1 + a_n cos 2 theta) through the two force levels: a_n = 2 (fx - fy) / (fx + fy)
  const double fx = kn * dx, fy = kn * dy;
  EXPECT_NEAR(f.all.f0, 0.5 * (fx + fy), 1e-9 * fx);
  EXPECT_NEAR(f.all.n.a, 2 * (fx - fy) / (fx + fy), 1e-12);
  EXPECT_NEAR(f.all.n.theta_deg, 0.0, 1e-9);
  EXPECT_LT(f.all.n.along_y(), 0.0);  // the x axis carries more: negative along y
  // the branches are shorter along x: 2 (lx - ly) / (lx + ly), major direction y
  const double lx = 2 * R - dx, ly = 2 * R - dy;
  EXPECT_NEAR(f.all.l.a, 2 * (ly - lx) / (lx + ly), 1e-9);
  EXPECT_NEAR(f.all.l.theta_deg, 90.0, 1e-6);
  EXPECT_NEAR(f.all.t.a, 0.0, 1e-15);  // frictionless
  EXPECT_EQ(f.oriented_grains, 0);     // disks have no long axis
  EXPECT_EQ(f.p.a, 0.0);
}

TEST(Fabric, SingleChainIsDiagOneZero) {
  // one row of disks touching along x, the cell too tall for any vertical contact
  Simulation along_x = lattice(5, 1, 1e-3, 2e-6, 0, 20e-3);
  const Fabric f = fabric(along_x);
  ASSERT_EQ(f.all.contacts, 5);
  EXPECT_NEAR(f.all.phi(0, 0), 1.0, 1e-15);
  EXPECT_NEAR(f.all.phi(1, 1), 0.0, 1e-15);
  EXPECT_NEAR(f.all.c.a, 2.0, 1e-14);
  EXPECT_NEAR(f.all.c.theta_deg, 0.0, 1e-12);
  EXPECT_NEAR(f.all.c.along_y(), -2.0, 1e-14);
  // a chain along y: the same with the direction turned
  std::vector<FabricContact> up;
  for (const auto& c : fabric_contacts(along_x.contacts())) up.push_back({c.ny, c.nx, c.fn, c.ft, c.ly, c.lx});
  const Fabric g = fabric_of(up, {});
  EXPECT_NEAR(g.all.c.a, 2.0, 1e-14);
  EXPECT_NEAR(g.all.c.theta_deg, 90.0, 1e-12);
  EXPECT_NEAR(g.all.c.along_y(), 2.0, 1e-14);
  // every contact in one rose bin, which holds the whole mean of 36 bins
  const Rose r = rose_of(up, {});
  EXPECT_NEAR(r.count[18], 36.0, 1e-12);
  double sum = 0;
  for (double v : r.count) sum += v;
  EXPECT_NEAR(sum, 36.0, 1e-12);
}

TEST(Fabric, AlignedOvalsHaveAp2AndEvenlyTurnedOnesAp0) {
  std::vector<OvalShape> shapes(6, OvalShape::make(2e-3, 1.2e-3));
  std::vector<Eigen::Vector3d> aligned, turned;
  for (int k = 0; k < 6; ++k) {
    aligned.emplace_back(5e-3 + 8e-3 * k, 20e-3, 0.3);
    turned.emplace_back(5e-3 + 8e-3 * k, 20e-3, kPi * k / 6.0);
  }
  Sample a = test::hand_sample(60e-3, shapes, aligned), b = test::hand_sample(60e-3, shapes, turned);
  const Fabric fa = fabric_of(PairList{}, a.particles, a.state), fb = fabric_of(PairList{}, b.particles, b.state);
  EXPECT_EQ(fa.oriented_grains, 6);
  EXPECT_NEAR(fa.p.a, 2.0, 1e-14);
  EXPECT_NEAR(fa.p.theta_deg, 0.3 * 180 / kPi, 1e-10);
  EXPECT_NEAR(fb.p.a, 0.0, 1e-14);
  // long axes a half turn apart are one axis
  b.state.theta[2] += kPi;
  EXPECT_NEAR(fabric_of(PairList{}, b.particles, b.state).p.a, 0.0, 1e-14);
}

TEST(Fabric, ThreeContactsByHand) {
  const double s = std::sqrt(0.5);
  const std::vector<FabricContact> c = {
      {1, 0, 2.0, 0.5, 2e-3, 0.2e-3},  // along x
      {0, 1, 1.0, -0.2, 0, 1.5e-3},    // along y
      {s, s, 1.5, 0.3, 1e-3, 1e-3},    // at 45 degrees
  };
  const Fabric f = fabric_of(c, {});
  // phi = (1/3) [1.5 0.5; 0.5 1.5]; a^c = 4 dev phi = [0 2/3; 2/3 0]
  EXPECT_NEAR(f.all.phi(0, 0), 0.5, 1e-15);
  EXPECT_NEAR(f.all.phi(0, 1), 1.0 / 6, 1e-15);
  EXPECT_NEAR(f.all.c.a, 2.0 / 3, 1e-15);
  EXPECT_NEAR(f.all.c.theta_deg, 45.0, 1e-12);
  // weights 1 / (1 + a^c : n n): 1, 1 and 1 / (1 + 2/3) = 3/5 at 45 degrees
  // N = (1/3) [2 + 0.45, 0.45; 0.45, 1 + 0.45], f0 = 1.3
  EXPECT_NEAR(f.all.f0, 1.3, 1e-15);
  const double k = 4.0 / 3.9;  // 4 / (3 f0)
  EXPECT_NEAR(f.all.n.a, k * std::hypot(0.5, 0.45), 1e-14);
  EXPECT_NEAR(f.all.n.theta_deg, 0.5 * std::atan2(0.45, 0.5) * 180 / kPi, 1e-12);
  // T = (1/3) [-0.09 0.35; 0.35 0.09]: 0.5 x 1/2 from x, -0.2 x -1/2 from y, and 0.6 x 0.3 x
  // [-1/2 0; 0 1/2] at 45 degrees
  EXPECT_NEAR(f.all.t.a, k * std::hypot(0.09, 0.35), 1e-14);
  EXPECT_NEAR(f.all.t.theta_deg, 0.5 * std::atan2(0.35, -0.09) * 180 / kPi, 1e-12);
  // L = (1/3) [2e-3 + 0.6e-3 s, 0.1e-3 + 0.6e-3 s; ., 1.5e-3 + 0.6e-3 s]
  const double lxx = 2e-3 + 0.6e-3 * s, lxy = 0.1e-3 + 0.6e-3 * s, lyy = 1.5e-3 + 0.6e-3 * s;
  EXPECT_NEAR(f.all.l0, (lxx + lyy) / 3, 1e-18);
  EXPECT_NEAR(f.all.l.a, 4.0 / (lxx + lyy) * std::hypot(0.5 * (lxx - lyy), lxy), 1e-13);
  // the strong network: f_n above the mean 1.5, the contact along x alone
  EXPECT_EQ(f.strong.contacts, 1);
  EXPECT_NEAR(f.strong.c.a, 2.0, 1e-15);
  EXPECT_EQ(f.weak.contacts, 2);
  EXPECT_NEAR(f.weak.phi(1, 1), 0.75, 1e-15);
  // the first-order stress ratio of the sum of the four, along y
  EXPECT_NEAR(f.all.qp_fabric(),
              0.5 * (f.all.c.tensor(1, 1) + f.all.n.tensor(1, 1) + f.all.t.tensor(1, 1) + f.all.l.tensor(1, 1)), 1e-15);
}

TEST(Fabric, StressIsTheSumOfForceTimesBranchOnAShearedPacking) {
  PackingSpec spec;
  spec.grid.columns = 16;
  spec.grid.rows = 32;
  spec.grid.aspect_ratio = 1.43;
  spec.grid.seed = 5;
  spec.max_strain_increment = 1e-4;
  spec.threads = 1;
  Simulation sim = compressing_packing(spec);
  sim.run(20000);
  start_biaxial_shear(sim, spec, 0.5, 2e-6);
  sim.run(2000);  // 0.4 % axial strain: friction mobilised, the stress deviatoric
  const auto contacts = fabric_contacts(sim.contacts());
  ASSERT_GT(contacts.size(), 600u);
  // sigma = (1/V) sum (f_n n + f_t t) (x) l, summed apart from the engine's StressSum
  long double s[2][2] = {{0, 0}, {0, 0}};
  for (const auto& c : contacts) {
    const long double f[2] = {c.fn * c.nx - c.ft * c.ny, c.fn * c.ny + c.ft * c.nx}, l[2] = {c.lx, c.ly};
    for (int a = 0; a < 2; ++a)
      for (int b = 0; b < 2; ++b) s[a][b] += f[a] * l[b];
  }
  const double V = sim.cell().area() * sim.cell().thickness_m;
  const Eigen::Matrix2d& sigma = sim.stress().sigma;
  const double p = mean_stress_p(sigma);
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b) EXPECT_NEAR(static_cast<double>(s[a][b] / V), sigma(a, b), 1e-12 * p);
  // not a trivial state: deviatoric, and the fabric accounts for the stress ratio to first order
  const double qp = deviator_q(sigma) / p;
  EXPECT_GT(qp, 0.2);
  const Fabric f = fabric_of(sim.contacts(), sim.particles(), sim.state());
  EXPECT_NEAR(f.all.qp_fabric(), qp, 0.1 * qp);
  // with its second-order terms (tools/paperlib/sff.py: the trace keeps the products of the
  // anisotropies, A_i:A_j = a_i a_j cos 2(theta_i - theta_j)) the relation is within 3.5 % of
  // q/p: its worst case at the 120 reversals of docs/data/repro_reversals.csv (20 runs of 8192
  // grains, three cycles) is 3.0 %, the first order's 18 %. Here (mid-loading) 0.1 % and 7.7 %.
  const auto dd = [](const Anisotropy& x, const Anisotropy& y) { return 0.5 * (x.tensor.array() * y.tensor.array()).sum(); };
  const double qp2 = f.all.qp_fabric() / (1 + 0.5 * (dd(f.all.c, f.all.n) + dd(f.all.c, f.all.l) + dd(f.all.n, f.all.l)));
  EXPECT_NEAR(qp2, qp, 0.035 * qp);
  EXPECT_LT(std::fabs(qp2 - qp), std::fabs(f.all.qp_fabric() - qp));
  EXPECT_GT(f.all.c.along_y(), 0.0);  // loading along y gathers the normals there
  EXPECT_GT(f.strong.c.a, f.all.c.a); // the strong network is the more anisotropic
}

}  // namespace
}  // namespace ovallab
