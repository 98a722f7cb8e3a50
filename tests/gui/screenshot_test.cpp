// End to end: ovallab-gui on the quick scene under Xvfb, a screenshot after 2000 steps, and
// checks that it shows the grains, the plots and the panel (not a blank or black window).
#include <gtest/gtest.h>
#include <stb_image.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <string>
#include <utility>
#include <vector>
#include "../common/scratch.h"
#include "process.h"

namespace {

struct Image {
  int w = 0, h = 0;
  unsigned char* px = nullptr;
  ~Image() { stbi_image_free(px); }
  const unsigned char* at(int x, int y) const { return px + 3 * (static_cast<std::size_t>(y) * w + x); }
};

struct RegionStats {
  int distinct = 0;        // colours at 5 bits per channel
  double non_white = 0;    // fraction of pixels darker than near-white
  double bright = 0;       // fraction of light pixels (text on the dark panel)
};

RegionStats stats(const Image& im, int x0, int y0, int x1, int y1) {
  std::set<int> colours;
  long n = 0, non_white = 0, bright = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      const unsigned char* p = im.at(x, y);
      colours.insert((p[0] >> 3) << 10 | (p[1] >> 3) << 5 | (p[2] >> 3));
      const int lum = (p[0] + p[1] + p[2]) / 3;
      non_white += lum < 235;
      bright += lum > 170;
      ++n;
    }
  return {static_cast<int>(colours.size()), double(non_white) / n, double(bright) / n};
}

}  // namespace

TEST(GuiScreenshot, QuickSceneShowsGrainsPlotsAndPanel) {
  if (std::system("command -v xvfb-run > /dev/null 2>&1") != 0) GTEST_SKIP() << "xvfb-run is not installed";
  const std::string out = ovallab::test::scratch("gui_shot.png").string();
  // under OVALLAB_ASAN: the GLX driver's allocations live in a module it unloads before exit,
  // so LeakSanitizer reports them in an "<unknown module>" that no suppression can name; the
  // window's process is not checked for leaks (the engine's are, in every other test)
  const std::vector<std::string> argv{"xvfb-run", "-a", "-s", "-screen 0 1600x900x24", OVALLAB_GUI_EXE, OVALLAB_QUICK_SCENE,
                                      "--screenshot", out, "--after-steps", "2000", "--quit"};
  const auto r = ovallab::test::run_program(argv, out + ".log", 180, {"ASAN_OPTIONS=detect_leaks=0"});
  ASSERT_EQ(r.code, 0) << r.text;
  Image im;
  int channels = 0;
  im.px = stbi_load(out.c_str(), &im.w, &im.h, &channels, 3);
  ASSERT_NE(im.px, nullptr) << "cannot read " << out;
  ASSERT_EQ(im.w, 1600);
  ASSERT_EQ(im.h, 900);

  // the window at scale 1: the panel column is the left 430 px; the scene view fills the rest,
  // the cell on its left and the 2x2 plots on its right (Layout::ScenePlots)
  const RegionStats panel = stats(im, 0, 0, 420, 900);
  const RegionStats scene = stats(im, 450, 60, 850, 880);
  const RegionStats plots = stats(im, 960, 60, 1590, 880);
  const RegionStats whole = stats(im, 0, 0, 1600, 900);
  std::printf("panel: %d colours, %.3f bright; scene: %d colours, %.3f non-white; plots: %d colours, %.3f non-white\n",
              panel.distinct, panel.bright, scene.distinct, scene.non_white, plots.distinct, plots.non_white);
  EXPECT_GT(whole.distinct, 100) << "a blank or black window";
  // panel: light text on the dark ImGui background
  EXPECT_GT(panel.bright, 0.008);  // measured 0.023 at 2000 steps
  EXPECT_LT(panel.bright, 0.6);
  // grains: many shades (colour map, outlines, anti-aliased edges) covering much of the cell
  EXPECT_GT(scene.distinct, 20);
  EXPECT_GT(scene.non_white, 0.25);
  EXPECT_LT(scene.non_white, 0.95);
  // plots: axes, ticks, labels and curves on white
  EXPECT_GT(plots.distinct, 10);
  EXPECT_GT(plots.non_white, 0.01);
  EXPECT_LT(plots.non_white, 0.5);
}
