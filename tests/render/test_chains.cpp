// force chains: colour, width, and the split at the periodic boundary
#include <gtest/gtest.h>

#include "render_test_util.h"

using namespace ovallab::render;
using namespace ovallab::render::test;

namespace {

const std::array<int, 3> white{255, 255, 255}, chain_dark{25, 25, 30};

ContactView contact(double x, double y, double lx, double ly, double fn) {
  ContactView c;
  c.xi = x, c.yi = y, c.lx = lx, c.ly = ly, c.fn_N = fn;
  return c;
}

RenderSettings chains_only() {
  RenderSettings s = plain_settings();
  s.draw_ovals = false;
  s.chain_width_px = 5.0;
  return s;
}

}  // namespace

TEST(Chains, KnownChainHasTheChainColour) {
  Frame f;
  f.contacts = {contact(0.3, 0.5, 0.3, 0.0, 10.0)};
  const RenderSettings s = chains_only();
  const Image img = render(f, s, 400, 400);
  const SceneView view = layout_boxes(f, s, 400, 400).view;
  EXPECT_TRUE(near(img.at_world(view, 0.45, 0.5), chain_dark, 3)) << str(img.at_world(view, 0.45, 0.5));
  EXPECT_EQ(img.at_world(view, 0.45, 0.55), white);
  EXPECT_EQ(img.at_world(view, 0.7, 0.5), white);  // beyond the end
}

TEST(Chains, DrawnOverOvals) {
  Frame f;
  ParticleView p;
  p.x = 0.3, p.y = 0.5, p.fn_sum_N = 80;
  set_shape(p, 0.1, 0.06, 0.036);
  f.particles = {p};
  f.contacts = {contact(0.3, 0.5, 0.0, 0.3, 10.0)};
  RenderSettings s = plain_settings();
  s.chain_width_px = 5.0;
  const Image img = render(f, s, 400, 400);
  const SceneView view = layout_boxes(f, s, 400, 400).view;
  EXPECT_TRUE(near(img.at_world(view, 0.3, 0.53), chain_dark, 3)) << str(img.at_world(view, 0.3, 0.53));
}

TEST(Chains, ChainAcrossThePeriodicBoundaryAppearsOnBothSides) {
  Frame f;
  f.contacts = {contact(0.9, 0.5, 0.2, 0.0, 10.0)};
  const RenderSettings s = chains_only();
  const Image img = render(f, s, 400, 400);
  const SceneView view = layout_boxes(f, s, 400, 400).view;
  EXPECT_TRUE(near(img.at_world(view, 0.95, 0.5), chain_dark, 3));
  EXPECT_TRUE(near(img.at_world(view, 0.05, 0.5), chain_dark, 3)) << "the re-entering piece is missing";
  EXPECT_EQ(img.at_world(view, 0.5, 0.5), white);
  EXPECT_EQ(img.at_world(view, 0.15, 0.5), white);  // ends at 0.1 after re-entering
}

TEST(Chains, SplitInASheredCellReentersThroughTheOppositeFace) {
  // h1 = (0.3, 1): leaving through the top face re-enters at the bottom, shifted by -h1
  Frame f;
  f.cell[0] = 1.0, f.cell[1] = 0.0, f.cell[2] = 0.3, f.cell[3] = 1.0;
  f.contacts = {contact(0.8, 0.9, 0.0, 0.2, 10.0)};
  const RenderSettings s = chains_only();
  const Image img = render(f, s, 500, 400);
  const SceneView view = layout_boxes(f, s, 500, 400).view;
  EXPECT_TRUE(near(img.at_world(view, 0.8, 0.95), chain_dark, 3));
  // the part beyond the top face, from (0.8, 1.0) to (0.8, 1.1), drawn at (0.5, 0.0) .. (0.5, 0.1)
  EXPECT_TRUE(near(img.at_world(view, 0.5, 0.05), chain_dark, 3)) << str(img.at_world(view, 0.5, 0.05));
  EXPECT_EQ(img.at_world(view, 0.8, 0.05), white);
}

TEST(Chains, StrongNetworkOnlyHidesWeakChains) {
  Frame f;
  f.contacts = {contact(0.2, 0.3, 0.3, 0.0, 30.0), contact(0.2, 0.7, 0.3, 0.0, 5.0)};
  RenderSettings s = chains_only();
  s.strong_chains_only = true;
  const Image img = render(f, s, 400, 400);
  const SceneView view = layout_boxes(f, s, 400, 400).view;
  EXPECT_TRUE(near(img.at_world(view, 0.35, 0.3), chain_dark, 3));
  EXPECT_EQ(img.at_world(view, 0.35, 0.7), white);
}
