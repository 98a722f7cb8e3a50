// colour maps against matplotlib's published end points, auto ranges
#include <gtest/gtest.h>

#include "colour.h"
#include "render_test_util.h"

using namespace ovallab::render;
using test::rgb;
using test::set_shape;

TEST(ColourMap, EndPointsMatchMatplotlib) {
  // viridis #440154 .. #fde725, magma #000004 .. #fcfdbf, cividis #00224e .. #fee838
  EXPECT_EQ(rgb(colour_map_rgb(ColourMap::Viridis, 0.0)), (std::array<int, 3>{68, 1, 84}));
  EXPECT_EQ(rgb(colour_map_rgb(ColourMap::Viridis, 1.0)), (std::array<int, 3>{253, 231, 37}));
  EXPECT_EQ(rgb(colour_map_rgb(ColourMap::Magma, 0.0)), (std::array<int, 3>{0, 0, 4}));
  EXPECT_EQ(rgb(colour_map_rgb(ColourMap::Magma, 1.0)), (std::array<int, 3>{252, 253, 191}));
  EXPECT_EQ(rgb(colour_map_rgb(ColourMap::Cividis, 0.0)), (std::array<int, 3>{0, 34, 78}));
  EXPECT_EQ(rgb(colour_map_rgb(ColourMap::Cividis, 1.0)), (std::array<int, 3>{254, 232, 56}));
  // out of range and NaN clamp
  EXPECT_EQ(colour_map_rgb(ColourMap::Viridis, -3.0), colour_map_rgb(ColourMap::Viridis, 0.0));
  EXPECT_EQ(colour_map_rgb(ColourMap::Viridis, 0.0 / 0.0), colour_map_rgb(ColourMap::Viridis, 0.0));
}

TEST(ColourRange, AutoIsZeroTo98thPercentile) {
  Frame f;
  for (int k = 0; k <= 100; ++k) {
    ParticleView p;
    set_shape(p, 0.01, 0.01);
    p.fn_sum_N = k;
    p.omega_rad_s = k % 2 ? -k : k;
    f.particles.push_back(p);
  }
  RenderSettings s;
  const ColourRange r = colour_range(f, s);
  EXPECT_DOUBLE_EQ(r.min, 0.0);
  EXPECT_DOUBLE_EQ(r.max, 98.0);
  s.colour_by = ColourQuantity::AngularVelocity;  // signed: symmetric about zero
  const ColourRange w = colour_range(f, s);
  EXPECT_DOUBLE_EQ(w.min, -98.0);
  EXPECT_DOUBLE_EQ(w.max, 98.0);
  s.auto_range = false;
  s.range_min = 5, s.range_max = 7;
  EXPECT_DOUBLE_EQ(colour_range(f, s).max, 7.0);
}
