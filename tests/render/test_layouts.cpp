// layouts: exact sizes, no GL errors, something drawn in every plot, legend colours of figures
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "canvas.h"
#include "render_test_util.h"
#include "../common/scratch.h"

using namespace ovallab::render;
using namespace ovallab::render::test;

namespace {

Frame small_frame() {
  Frame f;
  for (int k = 0; k < 16; ++k) {
    ParticleView p;
    p.x = 0.125 + 0.25 * (k % 4), p.y = 0.125 + 0.25 * (k / 4), p.theta = 0.3 * k;
    set_shape(p, 0.11, 0.08);
    p.fn_sum_N = 10.0 * k;
    p.n_contacts = k % 5;
    f.particles.push_back(p);
  }
  for (int k = 0; k < 16; ++k) {
    ContactView c;
    c.xi = f.particles[k].x, c.yi = f.particles[k].y, c.lx = 0.25, c.fn_N = 5.0 + k;
    f.contacts.push_back(c);
  }
  for (int k = 0; k <= 200; ++k) {
    SeriesPoint s;
    const double t = k / 100.0;
    s.eps_1 = 0.01 * std::sin(M_PI * t), s.gamma = 2 * s.eps_1, s.eps_v = -0.001 * t;
    s.q_over_p = 0.4 * std::sin(M_PI * t + 0.5), s.Z = 4.0 - 0.2 * t;
    s.cycle = 1 + k / 100;
    f.series.push_back(s);
  }
  f.title = "test";
  f.step = 42;
  f.stage_name = "cyclic shear";
  f.cycle = 2;
  f.phase = "loading";
  return f;
}

// pixels that are clearly coloured (not grey, not white)
int saturated_pixels(const Image& img, const PixelRect& r) {
  int n = 0;
  for (int y = r.y; y < r.y + r.h; ++y)
    for (int x = r.x; x < r.x + r.w; ++x) {
      const auto c = img.at(x, y);
      const int hi = std::max({c[0], c[1], c[2]}), lo = std::min({c[0], c[1], c[2]});
      n += hi - lo > 60;
    }
  return n;
}

}  // namespace

TEST(Layouts, FramesHaveTheAskedSizeAndNoGlError) {
  const Frame f = small_frame();
  for (Layout layout : {Layout::Scene, Layout::ScenePlots})
    for (auto [w, h] : {std::pair{642, 360}, std::pair{1920, 1080}, std::pair{360, 642}}) {
      RenderSettings s;
      s.layout = layout;
      s.periodic_images = w == 642;
      Renderer& r = renderer_at(w, h);
      r.draw(f, s, w, h);
      EXPECT_EQ(r.gl_error(), "");
      const auto px = r.read_pixels(w, h);
      EXPECT_EQ(px.size(), static_cast<size_t>(w) * h * 4);
      // the scene fits inside the image
      const LayoutBoxes b = layout_boxes(f, s, w, h);
      EXPECT_GE(b.scene.x, 0);
      EXPECT_LE(b.scene.x + b.scene.w, w);
      EXPECT_LE(b.scene.y + b.scene.h, h);
    }
}

TEST(Layouts, EmptyAndDegenerateFramesDraw) {
  Frame empty;
  RenderSettings s;
  s.layout = Layout::ScenePlots;
  const Image img = render(empty, s, 640, 360);
  EXPECT_EQ(img.rgba.size(), 640u * 360u * 4u);
  // non-finite values are not drawn and do not break the frame
  Frame bad = small_frame();
  bad.particles[0].x = std::nan("");
  bad.particles[1].fn_sum_N = std::nan("");
  bad.contacts[0].lx = std::nan("");
  bad.series[3].q_over_p = std::nan("");
  render(bad, s, 640, 360);
  Frame singular;
  singular.cell[3] = 0.0;
  EXPECT_THROW(renderer_at(64, 64).draw(singular, s, 64, 64), std::runtime_error);
}

TEST(Layouts, ScenePlotsDrawsEveryPlot) {
  const Frame f = small_frame();
  RenderSettings s;
  s.layout = Layout::ScenePlots;
  const Image img = render(f, s, 1280, 720);
  const LayoutBoxes b = layout_boxes(f, s, 1280, 720);
  ASSERT_EQ(b.plots.size(), 4u);
  for (const PixelRect& p : b.plots) {
    EXPECT_GT(p.w, 100);
    EXPECT_GT(p.h, 100);
    EXPECT_GE(p.x, b.scene.x + b.scene.w);  // right of the scene
    EXPECT_GT(saturated_pixels(img, p), 100) << "plot at " << p.x << "," << p.y << " is empty";
  }
  // and the scene itself: ovals drawn inside the scene box
  EXPECT_GT(saturated_pixels(img, b.scene), 1000);
  // no plots: the plot boxes stay white
  RenderSettings scene_only = s;
  scene_only.layout = Layout::Scene;
  const Image bare = render(f, scene_only, 1280, 720);
  EXPECT_EQ(saturated_pixels(bare, b.plots[3]), 0);
}

TEST(Layouts, ColourBarShowsTheMap) {
  const Frame f = small_frame();
  RenderSettings s;
  const Image img = render(f, s, 800, 600);
  const PixelRect bar = layout_boxes(f, s, 800, 600).colour_bar;
  ASSERT_GT(bar.h, 50);
  const int x = bar.x + bar.w / 2;
  EXPECT_TRUE(near(img.at(x, bar.y + bar.h - 2), rgb(colour_map_rgb(ColourMap::Viridis, 0.0)), 6));
  EXPECT_TRUE(near(img.at(x, bar.y + 1), rgb(colour_map_rgb(ColourMap::Viridis, 1.0)), 6));
}

TEST(Figures, ThreeRunsShowThreeLegendColours) {
  std::vector<RunSeries> runs;
  for (int r = 0; r < 3; ++r) {
    RunSeries run{"AR = " + std::to_string(1.25 + 0.2 * r), {}};
    for (int k = 0; k <= 100; ++k) {
      SeriesPoint s;
      s.eps_1 = 0.02 * std::sin(0.0628 * k), s.gamma = 2 * s.eps_1, s.eps_v = -0.0001 * k;
      s.q_over_p = (0.3 + 0.1 * r) * std::sin(0.0628 * k + 0.4), s.Z = 3.8 + 0.2 * r;
      run.series.push_back(s);
    }
    runs.push_back(run);
  }
  for (FigureKind kind : {FigureKind::StressRatioAxialStrain, FigureKind::CoordinationAxialStrain,
                          FigureKind::AllFour}) {
    const Image img = render_figure(runs, kind, 1600, 1200);
    EXPECT_EQ(img.at(2, 2), (std::array<int, 3>{255, 255, 255}));  // white background
    for (int r = 0; r < 3; ++r)
      EXPECT_GT(img.count_near(rgb(run_colour(r)), 8), 200) << "run " << r << " colour missing";
    EXPECT_LT(img.count_near(rgb(run_colour(3)), 8), 20);  // no fourth run
  }
}

TEST(Png, WritesAReadablePngAtomically) {
  const std::string path = ovallab::test::scratch("render_test.png").string();
  const Frame f = small_frame();
  render_frame_png(f, RenderSettings{}, 320, 240, path);
  FILE* fp = std::fopen(path.c_str(), "rb");
  ASSERT_NE(fp, nullptr);
  unsigned char sig[8] = {};
  EXPECT_EQ(std::fread(sig, 1, 8, fp), 8u);
  std::fclose(fp);
  EXPECT_EQ(sig[1], 'P');
  EXPECT_EQ(sig[2], 'N');
  EXPECT_EQ(sig[3], 'G');
  EXPECT_EQ(std::fopen((path + ".tmp").c_str(), "rb"), nullptr);  // the temporary is gone
  EXPECT_THROW(write_png("/nonexistent-dir/x.png", 2, 2, std::vector<std::uint8_t>(16)), std::runtime_error);
  EXPECT_THROW(write_png(path, 3, 2, std::vector<std::uint8_t>(16)), std::runtime_error);
}

// a title too long for its box is cut in its middle, between code points, and fits
TEST(Layouts, LongTitlesAreCutInTheMiddleToFit) {
  using ovallab::render::detail::fit_text;
  const auto chars = [](const std::string& t) {  // one unit per code point
    float n = 0;
    for (unsigned char c : t) n += (c & 0xC0) != 0x80 ? 1.0f : 0.0f;
    return n;
  };
  EXPECT_EQ(fit_text("short", 10, chars), "short");
  const std::string t = fit_text("undrained AR 1.43 [sample.aspect_ratio=1.25], stage 2: stress path", 30, chars);
  EXPECT_LE(chars(t), 30.0f);
  EXPECT_EQ(t.rfind("undrained AR", 0), 0u) << t;                     // its start...
  EXPECT_EQ(t.substr(t.size() - 11), "stress path") << t;              // ...its end
  EXPECT_NE(t.find("..."), std::string::npos) << t;
  // never half a code point: "μ" and "σ" are two bytes each
  const std::string g = fit_text("μμμμμμμμμμ σσσσσσσσσσ", 9, chars);
  EXPECT_LE(chars(g), 9.0f);
  // every two-byte lead is followed by its continuation byte, and no continuation is alone
  for (std::size_t i = 0; i < g.size(); ++i) {
    const auto c = static_cast<unsigned char>(g[i]);
    if ((c & 0xE0) == 0xC0) {
      ASSERT_LT(i + 1, g.size()) << g;
      EXPECT_EQ(static_cast<unsigned char>(g[i + 1]) & 0xC0, 0x80) << g;
      ++i;
    } else {
      EXPECT_NE(c & 0xC0, 0x80) << "a continuation byte without its lead at " << i << ": " << g;
    }
  }
  EXPECT_EQ(fit_text("abcdef", 2, chars), "...");
}
