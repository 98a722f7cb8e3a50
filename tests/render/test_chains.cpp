// force chains: colour, width, and the split at the periodic boundary
#include <gtest/gtest.h>

#include <algorithm>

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

// a dense scene (grains under 4 px thick, a million on a 4K frame): only the strong network,
// opacity growing with the force, over grains faded halfway to the background
TEST(Chains, DenseSceneDrawsTheStrongNetworkByForceOverFadedGrains) {
  Frame f;
  // grains 1.6 px thick at 400 px over the unit cell, in a corner away from the chains
  for (int k = 0; k < 50; ++k) {
    ParticleView p;
    p.x = 0.05 + 0.004 * (k % 10), p.y = 0.05 + 0.004 * (k / 10), p.fn_sum_N = 50;
    set_shape(p, 0.0025, 0.002);
    f.particles.push_back(p);
  }
  f.particles[0].x = 0.9, f.particles[0].y = 0.9;  // one alone, to read its colour
  f.particles[0].a = f.particles[0].b = 0.01;       // (the mean stays dense: b_px ~ 1.1)
  f.particles[0].r_end = 0.01, f.particles[0].r_side = 0.0;
  // mean fn = 15: the weak one (5) is not drawn; 30 is drawn, 10 less opaque than 40 would be
  f.contacts = {contact(0.2, 0.3, 0.3, 0.0, 30.0), contact(0.2, 0.7, 0.3, 0.0, 5.0), contact(0.2, 0.5, 0.3, 0.0, 10.0)};
  RenderSettings s = plain_settings();
  s.chain_width_px = 5.0;
  const Image img = render(f, s, 400, 400);
  const SceneView view = layout_boxes(f, s, 400, 400).view;
  EXPECT_EQ(img.at_world(view, 0.35, 0.7), white) << "a weak chain is drawn in a dense scene";
  EXPECT_EQ(img.at_world(view, 0.35, 0.5), white) << "a chain below the mean is drawn in a dense scene";
  // the strong chain at twice the mean: about a pixel wide, alpha 0.15 + 0.85 (2 - 1) / 2 = 0.575,
  // so its darkest pixel across is translucent, neither white nor the opaque chain colour
  int darkest = 255;
  for (int k = -3; k <= 3; ++k) darkest = std::min(darkest, img.at_world(view, 0.35, 0.3 + k / view.scale_px_per_m)[0]);
  EXPECT_GE(darkest, int(255 - 0.575 * (255 - 25)) - 4);
  EXPECT_LT(darkest, 200);
  // the lone grain: the colour map at 50 of 0..100, halfway to white
  const auto c = rgb(colour_map_rgb(ColourMap::Viridis, 0.5));
  const std::array<int, 3> half{(c[0] + 255 + 1) / 2, (c[1] + 255 + 1) / 2, (c[2] + 255 + 1) / 2};
  EXPECT_TRUE(near(img.at_world(view, 0.9, 0.9), half, 4)) << str(img.at_world(view, 0.9, 0.9)) << " want " << str(half);
  // the same frame with grains 10x larger is not dense: every chain drawn, the grains unfaded
  for (auto& p : f.particles) p.a *= 10, p.b *= 10, p.r_end *= 10, p.r_side *= 10, p.x *= 0.5, p.y *= 0.5;
  f.particles[0].x = 0.9, f.particles[0].y = 0.9;
  const Image big = render(f, s, 400, 400);
  EXPECT_TRUE(near(big.at_world(view, 0.35, 0.7), chain_dark, 3)) << str(big.at_world(view, 0.35, 0.7));
}
