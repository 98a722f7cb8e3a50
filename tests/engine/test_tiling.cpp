// K x K copies of a sheared periodic packing (Simulation::tiled, the scaling bench's packings),
// the same packing in another grain order (Simulation::reordered) and an edit that changes
// nothing: each goes on as the state it was made from, for every contact law. A tiling and a
// reordering carry each contact's history (a moment on i changing sign when the pair is seen
// from its other grain) and are evaluated with the springs held, as the tile was; before
// (issue 34) the first step advanced every tangential spring once more (a 2 x 2 tiling's stress
// 5.7e-5 off the tile's from the first step) and a carried rolling moment kept its sign.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <numeric>

#include "helpers.h"
#include "ovallab/engine/grain_order.h"
#include "ovallab/engine/packing.h"

namespace ovallab {
namespace {

// a sheared 8 x 8 packing (AR 1.43) of the law: prepared frictionless with the linear law, then
// 600 steps of biaxial shear with friction 0.5 under the law, so that every history is loaded
Simulation sheared_tile(const char* law) {
  const Simulation packed = test::dense_packing(8, 8, 1.43, 1e5);
  Material m = packed.material();
  m.contact_law = law;
  m.params<RollingResistance>() = {0.1, 0.2};
  EngineOptions o;
  o.dt_s = packed.dt();
  o.force_unstable_dt = true;
  Simulation tile(packed.particles(), packed.state(), packed.cell(), m, o);
  PackingSpec spec;
  start_biaxial_shear(tile, spec, 0.5, 2e-6);
  tile.run(600);
  return tile;
}

// the largest difference of the copies' net forces and torques from the tile's grains, over the
// largest contact force (torques over it times the largest half-width): the scale of what is
// summed (a grain's net force is a small difference of its contacts' forces)
struct CopyError {
  double force = 0, torque = 0, stress = 0;
};
CopyError copy_error(const Simulation& big, const Simulation& tile, std::size_t copies, const std::vector<std::int32_t>* order = nullptr) {
  const ParticleState a = big.state(), b = tile.state();
  const std::size_t n = b.size();
  double fmax = 0, amax = 0;
  for (double f : tile.contacts().fn) fmax = std::max(fmax, f);
  for (const auto& s : tile.particles().shape) amax = std::max(amax, s.a);
  CopyError e;
  for (std::size_t t = 0; t < copies; ++t)
    for (std::size_t q = 0; q < n; ++q) {
      const std::size_t g = t * n + q, p = order ? static_cast<std::size_t>((*order)[q]) : q;
      e.force = std::max(e.force, std::hypot(a.fx[g] - b.fx[p], a.fy[g] - b.fy[p]) / fmax);
      e.torque = std::max(e.torque, std::fabs(a.torque[g] - b.torque[p]) / (fmax * amax));
    }
  e.stress = (big.stress().sigma - tile.stress().sigma).norm() / tile.stress().sigma.norm();
  return e;
}

// For every law, a 2 x 2 and a 3 x 3 tiling go on as the tile: the same contacts, and forces,
// torques and stress within round-off at once and after 1, 10, 100 and 1000 more steps
TEST(Tiling, EveryCopyGoesOnAsTheTileForEveryLaw) {
  for (const char* law : {"linear", "rolling", "hertz_mindlin"}) {
    const Simulation base = sheared_tile(law);
    ASSERT_GT(base.stress().n_sliding, 0) << law;
    for (const int k : {2, 3}) {
      SCOPED_TRACE(::testing::Message() << law << ", " << k << " x " << k);
      Simulation tile = Simulation::reordered(base, [&] {
        std::vector<std::int32_t> id(base.particles().size());
        std::iota(id.begin(), id.end(), 0);
        return id;
      }(), EngineOptions{});
      EngineOptions o;
      o.threads = 2;
      Simulation big = Simulation::tiled(tile, k, o);
      const auto copies = static_cast<std::size_t>(k * k);
      ASSERT_EQ(big.particles().size(), tile.particles().size() * copies);
      EXPECT_EQ(big.stress().n_contacts, tile.stress().n_contacts * k * k);
      EXPECT_EQ(big.stress().n_sliding, tile.stress().n_sliding * k * k);
      EXPECT_DOUBLE_EQ(big.cell().H(0, 0), k * tile.cell().H(0, 0));
      int done = 0;
      for (const int steps : {0, 1, 10, 100, 1000}) {
        big.run(steps - done);
        tile.run(steps - done);
        done = steps;
        const CopyError e = copy_error(big, tile, copies);
        std::printf("tiling %s %dx%d after %4d steps: force %.2e torque %.2e stress %.2e\n", law, k, k, steps, e.force, e.torque, e.stress);
        // the positions are scaled by k (one rounding each): the copies' forces agree with the
        // tile's to 5e-12 of the largest contact force at once (measured), the stress to 6e-14; a
        // sheared packing is chaotic, and 1000 steps later they are within 2e-10 and 3e-12.
        // Before the fix the stress was 5.7e-5 off from the first step on
        const double tol = steps <= 10 ? 5e-11 : steps <= 100 ? 2e-10 : 2e-9;
        EXPECT_LT(e.force, tol) << steps << " steps";
        EXPECT_LT(e.torque, tol) << steps << " steps";
        EXPECT_LT(e.stress, steps <= 100 ? 1e-11 : 1e-10) << steps << " steps";
      }
    }
  }
}

// KX != KY (a frame's 16:9 cell from a tall tile): the copies are still the tile, their
// histories found across both tile counts
TEST(Tiling, AnOblongTilingIsTheTileToo) {
  const Simulation tile = sheared_tile("rolling");
  EngineOptions o;
  o.threads = 2;
  const int kx = 3, ky = 2;
  const Simulation big = Simulation::tiled(tile, kx, ky, o);
  ASSERT_EQ(big.particles().size(), tile.particles().size() * kx * ky);
  EXPECT_EQ(big.stress().n_contacts, tile.stress().n_contacts * kx * ky);
  EXPECT_EQ(big.stress().n_sliding, tile.stress().n_sliding * kx * ky);
  const CopyError e = copy_error(big, tile, static_cast<std::size_t>(kx * ky));
  EXPECT_LT(e.force, 5e-11);
  EXPECT_LT(e.torque, 5e-11);
  EXPECT_DOUBLE_EQ(big.cell().H(0, 0), kx * tile.cell().H(0, 0));
  EXPECT_DOUBLE_EQ(big.cell().H(1, 1), ky * tile.cell().H(1, 1));
  EXPECT_GT(big.memory_bytes(), 6 * tile.memory_bytes() * 9 / 10);
  EXPECT_THROW(Simulation::tiled(tile, 0, o), Error);
  EXPECT_THROW(Simulation::tiled(tile, std::int64_t{1} << 32, o), Error) << "a count past 32 bits is refused, not wrapped";
}

// The same packing in another grain order, for every law: the contacts are the same pairs with
// their histories (a rolling moment seen from the other grain changes sign), so the forces,
// torques and stress agree to round-off at once and after 1, 10 and 100 steps
TEST(Tiling, AReorderedPackingGoesOnAsTheOriginalForEveryLaw) {
  for (const char* law : {"linear", "rolling", "hertz_mindlin"}) {
    const Simulation base = sheared_tile(law);
    const std::size_t n = base.particles().size();
    std::vector<std::int32_t> reversed(n);
    for (std::size_t g = 0; g < n; ++g) reversed[g] = static_cast<std::int32_t>(n - 1 - g);
    for (const auto& [name, order] : {std::pair{"reversed", reversed}, std::pair{"shuffled", shuffled_order(n, 3)}}) {
      SCOPED_TRACE(::testing::Message() << law << ", " << name);
      std::vector<std::int32_t> id(n);
      std::iota(id.begin(), id.end(), 0);
      Simulation same = Simulation::reordered(base, id, EngineOptions{});
      Simulation r = Simulation::reordered(base, order, EngineOptions{});
      EXPECT_EQ(r.stress().n_contacts, same.stress().n_contacts);
      EXPECT_EQ(r.stress().n_sliding, same.stress().n_sliding);
      int done = 0;
      for (const int steps : {0, 1, 10, 100}) {
        r.run(steps - done);
        same.run(steps - done);
        done = steps;
        const CopyError e = copy_error(r, same, 1, &order);
        std::printf("reorder %s %s after %4d steps: force %.2e torque %.2e stress %.2e\n", law, name, steps, e.force, e.torque, e.stress);
        // measured: 1e-12 of the largest contact force at once, 6e-12 after 100 steps; the stress
        // to 2e-13. Before the fix a carried rolling moment kept its sign: sigma 5.7e-6 off after
        // one step, 2.1e-4 after ten
        EXPECT_LT(e.force, steps <= 10 ? 2e-11 : 1e-10) << steps << " steps";
        EXPECT_LT(e.torque, steps <= 10 ? 2e-11 : 1e-10) << steps << " steps";
        EXPECT_LT(e.stress, 1e-12) << steps << " steps";
      }
    }
  }
}

// the bits of a run's state: the grains' rows and the pairs' history and forces
std::string state_bits(const Simulation& s) {
  const Data& d = s.data();
  std::string b(reinterpret_cast<const char*>(d.grains.data()), d.grains.size() * sizeof(GrainRow));
  b.append(reinterpret_cast<const char*>(d.pairs.history.data()), d.pairs.history.size() * sizeof(double));
  b.append(reinterpret_cast<const char*>(d.pair_force.data()), d.pair_force.size() * sizeof(PairForce));
  b.append(reinterpret_cast<const char*>(d.theta.data()), d.theta.size() * sizeof(double));
  const EnergyBudget e = s.energy();
  b.append(reinterpret_cast<const char*>(&e), sizeof e);
  return b;
}

// An edit that changes nothing (every array set to itself, as Python's set_state does) leaves
// the run's bits as they are, for every law: before (issue 34), the edit evaluated the forces and
// the next step again, so the springs advanced twice (sigma 4.6e-5 off after one step)
TEST(Tiling, AnEditThatChangesNothingLeavesEveryBit) {
  for (const char* law : {"linear", "rolling", "hertz_mindlin"}) {
    SCOPED_TRACE(law);
    const Simulation base = sheared_tile(law);
    std::vector<std::int32_t> id(base.particles().size());
    std::iota(id.begin(), id.end(), 0);
    Simulation edited = Simulation::reordered(base, id, EngineOptions{}), plain = Simulation::reordered(base, id, EngineOptions{});
    ASSERT_EQ(state_bits(edited), state_bits(plain));
    edited.edit_state([](ParticleState& st) {
      const ParticleState copy = st;
      st.sx = copy.sx, st.sy = copy.sy, st.theta = copy.theta, st.vx = copy.vx, st.vy = copy.vy, st.omega = copy.omega;
    });
    EXPECT_EQ(state_bits(edited), state_bits(plain));
    edited.run(50);
    plain.run(50);
    EXPECT_EQ(state_bits(edited), state_bits(plain)) << "50 steps on";
    EXPECT_EQ(edited.stress().sigma, plain.stress().sigma);
  }
}

}  // namespace
}  // namespace ovallab
