// ovals: fill colour from the map, background outside, and the exact four-arc outline
#include <gtest/gtest.h>

#include <cmath>

#include "render_test_util.h"

using namespace ovallab::render;
using namespace ovallab::render::test;

namespace {

ParticleView oval(double x, double y, double theta, double a, double b, double fn) {
  ParticleView p;
  p.x = x, p.y = y, p.theta = theta;
  set_shape(p, a, b);  // the default end-arc radius b^2/a
  p.fn_sum_N = fn;
  return p;
}

// reference signed distance (m) of the four-arc oval in its body frame, in double, following
// the definition: fold to the first quadrant; on the end-arc side of the line through the
// side-arc centre (0, -(R - b)) and the end-arc centre (a - r, 0), the end circle, else the side circle
double reference_sd(double x, double y, double a, double b, double r) {
  x = std::abs(x), y = std::abs(y);
  if (a == b) return std::hypot(x, y) - a;
  const double R = (a * a - 2 * a * r + b * b) / (2 * (b - r));
  const double cx = a - r, cy = -(R - b);
  const double side = cx * (y - cy) - (0.0 - cy) * (x - 0.0);  // cross(ce - cs, q - cs)
  return side < 0 ? std::hypot(x - cx, y) - r : std::hypot(x, y - cy) - R;
}

const std::array<int, 3> white{255, 255, 255};

}  // namespace

TEST(Ovals, FillHasTheColourOfItsForceAndOutsideIsBackground) {
  Frame f;
  f.particles = {oval(0.3, 0.5, 0.0, 0.12, 0.08, 50.0), oval(0.7, 0.5, 0.0, 0.12, 0.12, 90.0)};
  const RenderSettings s = plain_settings();
  const Image img = render(f, s, 400, 400);
  const SceneView view = layout_boxes(f, s, 400, 400).view;
  // off the axis line and the rim: the pure fill
  const auto expect_a = rgb(colour_map_rgb(ColourMap::Viridis, 0.5));
  const auto expect_b = rgb(colour_map_rgb(ColourMap::Viridis, 0.9));
  EXPECT_TRUE(near(img.at_world(view, 0.3, 0.54), expect_a, 3)) << str(img.at_world(view, 0.3, 0.54));
  EXPECT_TRUE(near(img.at_world(view, 0.7, 0.44), expect_b, 3)) << str(img.at_world(view, 0.7, 0.44));
  // between and around the grains: background
  EXPECT_EQ(img.at_world(view, 0.5, 0.5), white);
  EXPECT_EQ(img.at_world(view, 0.3, 0.65), white);
  EXPECT_EQ(img.at_world(view, 0.05, 0.05), white);
  // another map changes the fill
  RenderSettings m = s;
  m.colour_map = ColourMap::Magma;
  const Image img_m = render(f, m, 400, 400);
  EXPECT_TRUE(near(img_m.at_world(view, 0.3, 0.54), rgb(colour_map_rgb(ColourMap::Magma, 0.5)), 3));
}

TEST(Ovals, OutlineIsTheExactFourArcShape) {
  // an elongated oval (AR 3) rotated by 0.6 rad: the ellipse and the box with the same a, b
  // contain pixels the oval does not, near the ends and between the arcs
  const double a = 0.3, b = 0.1, theta = 0.6, cx = 0.5, cy = 0.5;
  Frame f;
  f.particles = {oval(cx, cy, theta, a, b, 60.0)};
  const RenderSettings s = plain_settings();
  const int size = 800;
  const Image img = render(f, s, size, size);
  const LayoutBoxes boxes = layout_boxes(f, s, size, size);
  const SceneView view = boxes.view;
  const double px = 1.0 / view.scale_px_per_m;
  int inside = 0, outside = 0, in_ellipse_not_oval = 0, wrong = 0;
  // inside the cell, away from its outline
  const PixelRect& cell = boxes.scene;
  for (int y = cell.y + 4; y < cell.y + cell.h - 4; ++y)
    for (int x = cell.x + 4; x < cell.x + cell.w - 4; ++x) {
      // pixel centre in world, then body frame
      const double wx = (x + 0.5 - view.origin_x) / view.scale_px_per_m;
      const double wy = (view.origin_y - (y + 0.5)) / view.scale_px_per_m;
      const double c = std::cos(theta), sn = std::sin(theta);
      const double bx = c * (wx - cx) + sn * (wy - cy), by = -sn * (wx - cx) + c * (wy - cy);
      const double sd = reference_sd(bx, by, a, b, b * b / a) / px;  // px
      const bool background = img.at(x, y) == white;
      if (sd < -1.5) {
        ++inside;
        wrong += background;
        if (background && wrong < 5) ADD_FAILURE() << "inside but background at " << x << "," << y << " body " << bx << "," << by;
      } else if (sd > 1.0) {
        ++outside;
        wrong += !background;
        if (!background && wrong < 5) ADD_FAILURE() << "outside but drawn at " << x << "," << y << " body " << bx << "," << by;
        const bool in_ellipse = (bx / a) * (bx / a) + (by / b) * (by / b) < 1.0;
        in_ellipse_not_oval += in_ellipse;
      }
    }
  EXPECT_GT(inside, 10000);
  EXPECT_GT(in_ellipse_not_oval, 200);  // the test can tell the oval from an ellipse
  if (wrong > 0) write_png(::testing::TempDir() + "ovallab_outline_fail.png", size, size, img.rgba);
  EXPECT_EQ(wrong, 0) << "pixels disagreeing with the exact outline (inside " << inside << ", outside "
                      << outside << ")";
}

TEST(Ovals, DiskAndOrientation) {
  // a disk of radius 0.1 and an oval along y (theta = pi/2): its ends are up and down
  Frame f;
  f.particles = {oval(0.25, 0.5, 0.0, 0.1, 0.1, 40.0), oval(0.7, 0.5, M_PI / 2, 0.2, 0.08, 40.0)};
  const RenderSettings s = plain_settings();
  const Image img = render(f, s, 400, 400);
  const SceneView view = layout_boxes(f, s, 400, 400).view;
  EXPECT_NE(img.at_world(view, 0.25, 0.5 + 0.09), white);
  EXPECT_EQ(img.at_world(view, 0.25, 0.5 + 0.11), white);
  EXPECT_NE(img.at_world(view, 0.7, 0.5 + 0.18), white);  // along the long axis
  EXPECT_EQ(img.at_world(view, 0.7 + 0.12, 0.5), white);  // across it
  // the long axis line is darker than the fill beside it
  const auto on_axis = img.at_world(view, 0.7, 0.55), beside = img.at_world(view, 0.7 + 0.04, 0.55);
  EXPECT_LT(on_axis[0] + on_axis[1] + on_axis[2], beside[0] + beside[1] + beside[2] - 30);
}

TEST(Ovals, GrainAcrossTheBoundaryIsDrawnOnBothSides) {
  Frame f;
  f.particles = {oval(0.02, 0.5, 0.0, 0.1, 0.05, 50.0)};
  const RenderSettings s = plain_settings();
  const Image img = render(f, s, 400, 400);
  const SceneView view = layout_boxes(f, s, 400, 400).view;
  EXPECT_NE(img.at_world(view, 0.05, 0.5 + 0.02), white);
  EXPECT_NE(img.at_world(view, 0.96, 0.5 + 0.02), white);  // its image re-enters at the right
  EXPECT_EQ(img.at_world(view, 0.5, 0.5), white);
}

TEST(Ovals, PeriodicImagesRepeatTheCellAround) {
  Frame f;
  f.particles = {oval(0.5, 0.5, 0.0, 0.1, 0.07, 50.0)};
  RenderSettings s = plain_settings();
  s.periodic_images = true;
  const Image img = render(f, s, 600, 600);
  const SceneView view = layout_boxes(f, s, 600, 600).view;
  // the cell's own grain, and its images one cell right and one cell down (veiled, not white)
  EXPECT_NE(img.at_world(view, 0.5, 0.53), white);
  EXPECT_NE(img.at_world(view, 1.5, 0.53), white);
  EXPECT_NE(img.at_world(view, 0.5, -0.47), white);
  EXPECT_EQ(img.at_world(view, 1.0 - 0.2, 0.5), white);
}
