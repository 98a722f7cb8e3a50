// K x K copies of a sheared periodic packing (Simulation::tiled, the scaling bench's packings):
// every copy of a grain feels the tile's force, every contact keeps the tile's history, and the
// large packing goes on as the tile does.
#include <gtest/gtest.h>

#include <cmath>

#include "helpers.h"
#include "ovallab/engine/packing.h"

namespace ovallab {
namespace {

TEST(Tiling, EveryCopyFeelsTheTilesForcesAndKeepsItsHistory) {
  Simulation tile = test::dense_packing(8, 8, 1.43, 1e5);
  PackingSpec spec;
  start_biaxial_shear(tile, spec, 0.5, 2e-6);  // friction on: tangential springs to carry
  tile.run(500);
  ASSERT_GT(tile.stress().n_sliding, 0);
  const int k = 3;
  EngineOptions o;
  o.threads = 2;
  Simulation big = Simulation::tiled(tile, k, o);
  big.evaluate();
  const std::size_t n = tile.particles().size();
  ASSERT_EQ(big.particles().size(), n * k * k);
  EXPECT_EQ(big.stress().n_contacts, tile.stress().n_contacts * k * k);
  EXPECT_EQ(big.stress().n_sliding, tile.stress().n_sliding * k * k);
  // the tile evaluated afresh at its own positions, as the copies are (an evaluation advances
  // the tangential springs by the current velocities, as a step would)
  Simulation again = Simulation::tiled(tile, 1, o);
  again.evaluate();
  double fmax = 0;
  for (double f : again.state().fx) fmax = std::max(fmax, std::fabs(f));
  ASSERT_GT(fmax, 0);
  for (std::size_t t = 0; t < static_cast<std::size_t>(k * k); ++t)
    for (std::size_t p = 0; p < n; ++p) {
      // the same contacts summed in another order: round-off
      EXPECT_NEAR(big.state().fx[t * n + p], again.state().fx[p], 1e-9 * fmax) << "tile " << t << " grain " << p;
      EXPECT_NEAR(big.state().fy[t * n + p], again.state().fy[p], 1e-9 * fmax) << "tile " << t << " grain " << p;
      EXPECT_NEAR(big.state().torque[t * n + p], again.state().torque[p], 1e-9 * fmax * 1e-2);
      EXPECT_EQ(big.state().n_contacts[t * n + p], again.state().n_contacts[p]);
    }
  // the stress is intensive: the same, to round-off; the cell K times larger
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b)
      EXPECT_NEAR(big.stress().sigma(a, b), again.stress().sigma(a, b), 1e-9 * again.stress().sigma.norm());
  EXPECT_DOUBLE_EQ(big.cell().H(0, 0), k * tile.cell().H(0, 0));
  // and sheared on, the copies stay the tile (to round-off, for a while: a DEM run is chaotic)
  big.run(200);
  again.run(200);
  EXPECT_NEAR(big.stress().sigma(1, 1), again.stress().sigma(1, 1), 1e-6 * again.stress().sigma(1, 1));
  EXPECT_GT(big.memory_bytes(), 9 * again.memory_bytes() * 9 / 10);
  EXPECT_THROW(Simulation::tiled(tile, 0, o), Error);
}

// KX != KY (a frame's 16:9 cell from a tall tile): the copies are still the tile, their
// histories found across both tile counts
TEST(Tiling, AnOblongTilingIsTheTileToo) {
  Simulation tile = test::dense_packing(8, 8, 1.43, 1e5);
  PackingSpec spec;
  start_biaxial_shear(tile, spec, 0.5, 2e-6);
  tile.run(500);
  ASSERT_GT(tile.stress().n_sliding, 0);
  EngineOptions o;
  o.threads = 2;
  const int kx = 3, ky = 2;
  Simulation big = Simulation::tiled(tile, kx, ky, o);
  big.evaluate();
  Simulation again = Simulation::tiled(tile, 1, 1, o);
  again.evaluate();
  const std::size_t n = tile.particles().size();
  ASSERT_EQ(big.particles().size(), n * kx * ky);
  EXPECT_EQ(big.stress().n_contacts, again.stress().n_contacts * kx * ky);
  EXPECT_EQ(big.stress().n_sliding, again.stress().n_sliding * kx * ky);
  double fmax = 0;
  for (double f : again.state().fx) fmax = std::max(fmax, std::fabs(f));
  for (std::size_t t = 0; t < static_cast<std::size_t>(kx * ky); ++t)
    for (std::size_t p = 0; p < n; ++p) {
      EXPECT_NEAR(big.state().fx[t * n + p], again.state().fx[p], 1e-9 * fmax) << "tile " << t << " grain " << p;
      EXPECT_NEAR(big.state().fy[t * n + p], again.state().fy[p], 1e-9 * fmax) << "tile " << t << " grain " << p;
    }
  EXPECT_DOUBLE_EQ(big.cell().H(0, 0), kx * tile.cell().H(0, 0));
  EXPECT_DOUBLE_EQ(big.cell().H(1, 1), ky * tile.cell().H(1, 1));
  EXPECT_NEAR(big.stress().sigma(1, 1), again.stress().sigma(1, 1), 1e-9 * again.stress().sigma.norm());
}

}  // namespace
}  // namespace ovallab
