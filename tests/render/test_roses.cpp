// rose diagrams: petals where the directions are, none where they are not, and the roses take
// their column beside the plots
#include <gtest/gtest.h>

#include "render_test_util.h"

using namespace ovallab::render;
using namespace ovallab::render::test;

namespace {

// every direction in the bin at 90 degrees: a chain of contacts along y
RoseView chain_along_y() {
  RoseView r;
  r.title = "chain";
  r.filled.assign(36, 0.0);
  r.filled[18] = 36.0;
  return r;
}

TEST(Roses, PetalsStandWhereTheNormalsAreAndNowhereElse) {
  const int w = 400, h = 400;
  renderer_at(w, h).draw_roses({chain_along_y()}, 1, "", w, h);
  Image img;
  img.width = w, img.height = h;
  img.rgba = renderer_at(w, h).read_pixels(w, h);
  // the petal: blue straight above and below the centre, white to its sides
  const std::array<int, 3> white{255, 255, 255};
  int above = 0, beside = 0;
  for (int y = 40; y < 190; ++y) above += !near(img.at(w / 2, y), white, 30);
  for (int x = 40; x < 170; ++x) beside += !near(img.at(x, 200), white, 30) && !near(img.at(x, 200), {190, 190, 190}, 40);
  EXPECT_GT(above, 100) << "no petal along y";
  EXPECT_LT(beside, 10) << "a petal along x where no normal points";
}

TEST(Roses, SitBesideThePlotsWhenTheFrameHasThem) {
  Frame f;
  f.cell[0] = f.cell[3] = 1.0;
  f.roses = {chain_along_y(), chain_along_y()};
  RenderSettings s;
  s.layout = Layout::ScenePlots;
  const LayoutBoxes b = layout_boxes(f, s, 1600, 900);
  ASSERT_EQ(b.roses.size(), 2u);
  const int with = b.plot_panels[0].w;
  for (const auto& p : b.plot_panels) EXPECT_LE(p.x + p.w, b.roses[0].x + 1);  // right of every plot
  s.roses = false;
  EXPECT_TRUE(layout_boxes(f, s, 1600, 900).roses.empty());
  f.roses.clear();
  s.roses = true;
  EXPECT_TRUE(layout_boxes(f, s, 1600, 900).roses.empty());
  // without roses the plots take the third column back: a third wider each
  EXPECT_NEAR(layout_boxes(f, s, 1600, 900).plot_panels[0].w, 1.5 * with, 2.0);
}

}  // namespace
