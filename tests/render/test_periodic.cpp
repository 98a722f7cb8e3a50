// periodic geometry on the cpu: chain splitting and images of straddling grains
#include <gtest/gtest.h>

#include <cmath>

#include "periodic.h"

using namespace ovallab::render::detail;

TEST(Periodic, SplitAtOneFaceKeepsTheLengthAndWrapsTheRest) {
  const double h[4] = {2.0, 0.0, 0.0, 1.0};
  const Cell cell = make_cell(h);
  std::vector<std::array<double, 4>> pieces;
  split_periodic(cell, 1.9, 0.5, 0.3, 0.0, pieces);
  ASSERT_EQ(pieces.size(), 2u);
  EXPECT_NEAR(pieces[0][2], 2.0, 1e-12);  // up to the right face
  EXPECT_NEAR(pieces[1][0], 0.0, 1e-12);  // re-enters at the left
  EXPECT_NEAR(pieces[1][2], 0.2, 1e-12);
}

TEST(Periodic, SplitThroughACornerOfAShearedCell) {
  const double h[4] = {1.0, 0.0, 0.4, 1.0};
  const Cell cell = make_cell(h);
  std::vector<std::array<double, 4>> pieces;
  split_periodic(cell, 1.3, 0.9, 0.2, 0.2, pieces);
  double length = 0;
  for (const auto& p : pieces) {
    length += std::hypot(p[2] - p[0], p[3] - p[1]);
    // every piece lies in the cell
    for (int e = 0; e < 2; ++e) {
      const auto s = cell.to_frac(p[2 * e], p[2 * e + 1]);
      EXPECT_GE(s[0], -1e-9);
      EXPECT_LE(s[0], 1 + 1e-9);
      EXPECT_GE(s[1], -1e-9);
      EXPECT_LE(s[1], 1 + 1e-9);
    }
  }
  EXPECT_GE(pieces.size(), 2u);
  EXPECT_NEAR(length, std::hypot(0.2, 0.2), 1e-12);
}

TEST(Periodic, StraddlingGrainsGetImages) {
  const double h[4] = {1.0, 0.0, 0.0, 1.0};
  const Cell cell = make_cell(h);
  std::vector<std::array<int, 2>> shifts;
  straddle_images(cell, 0.5, 0.5, 0.1, shifts);
  EXPECT_TRUE(shifts.empty());
  straddle_images(cell, 0.05, 0.97, 0.1, shifts);  // near the top-left corner: three images
  EXPECT_EQ(shifts.size(), 3u);
}

TEST(Periodic, DegenerateCellIsRefused) {
  EXPECT_THROW(make_cell(std::array<double, 4>{1, 0, 2, 0}.data()), std::runtime_error);
}
