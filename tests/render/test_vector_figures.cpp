// PDF and SVG figures: cairo draws the PNG's layout with its colours (compared pixel block by
// block with the OpenGL PNG), the text stays text, and a file is written whole or not at all.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "cairo_canvas.h"
#include "layout.h"
#include "render_test_util.h"
#include "../common/scratch.h"

using namespace ovallab::render;
using namespace ovallab::render::test;
namespace fs = std::filesystem;

namespace {

std::vector<RunSeries> two_runs() {
  std::vector<RunSeries> runs(2);
  for (int r = 0; r < 2; ++r) {
    runs[r].label = r == 0 ? "AR 1.25 & <disks>" : "AR 1.67";  // XML's specials in a user label
    for (int k = 0; k <= 300; ++k) {
      SeriesPoint s;
      const double t = k / 100.0;
      s.eps_1 = 0.01 * std::sin(M_PI * t) * (1 + 0.3 * r), s.gamma = 1.8 * s.eps_1, s.eps_v = -0.002 * t + 0.001 * r;
      s.q_over_p = 0.5 * std::sin(M_PI * t + 0.4) * (1 - 0.2 * r), s.Z = 4.2 - 0.3 * t + 0.1 * r;
      runs[r].series.push_back(s);
    }
  }
  return runs;
}

detail::Drawing figure(const std::vector<RunSeries>& runs, FigureKind kind, int w, int h) {
  return [&runs, kind, w, h](detail::Canvas& c) { detail::draw_figure_canvas(c, runs, kind, w, h); };
}

// the largest difference (0..255) between the mean colours of two images' 16 x 16 px blocks: a
// line or a label a few pixels off its place moves a block's mean, antialiasing hardly does
double block_difference(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b, int w, int h) {
  constexpr int kBlock = 16;
  double worst = 0;
  for (int by = 0; by + kBlock <= h; by += kBlock)
    for (int bx = 0; bx + kBlock <= w; bx += kBlock)
      for (int c = 0; c < 3; ++c) {
        double sa = 0, sb = 0;
        for (int y = by; y < by + kBlock; ++y)
          for (int x = bx; x < bx + kBlock; ++x) {
            const std::size_t i = (static_cast<std::size_t>(y) * w + x) * 4 + c;
            sa += a[i], sb += b[i];
          }
        worst = std::max(worst, std::abs(sa - sb) / (kBlock * kBlock));
      }
  return worst;
}

fs::path fresh(const std::string& name) {
  const fs::path d = ovallab::test::scratch("vector_" + name);
  fs::create_directories(d);
  return d;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

TEST(VectorFigures, CairoDrawsThePngsLayoutAndColours) {
  const int w = 960, h = 720;
  const auto runs = two_runs();
  const Image gl = render_figure(runs, FigureKind::AllFour, w, h);
  const auto cairo = detail::cairo_rgba(figure(runs, FigureKind::AllFour, w, h), w, h);
  const double same = block_difference(gl.rgba, cairo, w, h);
  // the measure tells layouts apart: the figure laid out 4 px narrower (its right half moves by
  // 1-4 px), and another figure
  const auto narrower = detail::cairo_rgba(figure(runs, FigureKind::AllFour, w - 4, h), w, h);
  const auto other = detail::cairo_rgba(figure(runs, FigureKind::StressRatioAxialStrain, w, h), w, h);
  const double moved = block_difference(gl.rgba, narrower, w, h), apart = block_difference(gl.rgba, other, w, h);
  std::printf("block difference GL/cairo %.1f, 4 px narrower %.1f, another figure %.1f\n", same, moved, apart);
  EXPECT_LT(same, 15.0);  // 9.7 measured: the glyphs' antialiasing (atlas against outlines)
  EXPECT_GT(moved, 2 * same);
  EXPECT_GT(apart, 3 * same);
  // the runs' colours cover about as many pixels in both
  Image c{w, h, cairo};
  for (int r = 0; r < 2; ++r) {
    const auto colour = rgb(run_colour(r));
    const int n_gl = gl.count_near(colour, 40), n_cairo = c.count_near(colour, 40);
    EXPECT_GT(n_gl, 500) << "run " << r;
    EXPECT_NEAR(n_cairo, n_gl, 0.35 * n_gl) << "run " << r << " colour " << str(colour);
  }
}

TEST(VectorFigures, PdfAndSvgKeepTheirTextAsText) {
  const fs::path d = fresh("text");
  const auto runs = two_runs();
  write_figure(runs, FigureKind::AllFour, 1600, 1200, (d / "f.pdf").string());
  write_figure(runs, FigureKind::AllFour, 1600, 1200, (d / "f.svg").string());
  const std::string pdf = slurp(d / "f.pdf"), svg = slurp(d / "f.svg");
  EXPECT_EQ(pdf.rfind("%PDF-", 0), 0u);
  EXPECT_NE(pdf.find("DejaVuSans"), std::string::npos) << "the embedded font, given to cairo";
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_NE(svg.find("width=\"1200pt\""), std::string::npos) << "0.75 pt a pixel";
  EXPECT_NE(svg.find(">stress ratio q/p</text>"), std::string::npos);
  EXPECT_NE(svg.find("transform=\"rotate(-90"), std::string::npos) << "the y axis label, upright";
  // markup: a subscript is a smaller tspan lifted below the line, and the text after it shifts back
  const auto sub = svg.find("axial strain ε<tspan dy=\"");
  ASSERT_NE(sub, std::string::npos);
  EXPECT_NE(svg.find(">1</tspan><tspan dy=\"-", sub), std::string::npos) << svg.substr(sub, 200);
  EXPECT_NE(svg.find("AR 1.25 &amp; &lt;disks&gt;"), std::string::npos) << "a user label, escaped";
  EXPECT_NE(svg.find("font-family=\"DejaVu Sans, sans-serif\""), std::string::npos);
  EXPECT_FALSE(fs::exists(d / "f.pdf.tmp") || fs::exists(d / "f.svg.tmp"));
}

TEST(VectorFigures, ChartsAndRosesWriteToo) {
  const fs::path d = fresh("kinds");
  ChartPanel p;
  p.title = "p against the strain";
  p.x_label = "ε_v (%)";
  p.y_label = "p (kPa)";
  p.log_y = true;
  ChartLine l;
  l.label = "loading";
  l.x = {0, 1, 2};
  l.y = {10, 100, 1000};
  p.lines.push_back(l);
  write_chart({p, p}, 2, 800, 400, (d / "chart.svg").string());
  RoseView rose;
  rose.title = "contact normals";
  rose.filled = {1.2, 0.9, 0.8, 1.1};
  rose.filled_label = "count";
  write_roses({rose}, 1, "roses", 400, 400, (d / "rose.pdf").string());
  EXPECT_NE(slurp(d / "chart.svg").find(">p against the strain</text>"), std::string::npos);
  EXPECT_GT(fs::file_size(d / "rose.pdf"), 1000u);
}

TEST(VectorFigures, AFileIsWrittenWholeOrNotAtAll) {
  const fs::path d = fresh("refused");
  const auto runs = two_runs();
  // another extension: refused, naming the formats
  try {
    write_figure(runs, FigureKind::AllFour, 400, 300, (d / "f.jpg").string());
    ADD_FAILURE() << "a .jpg was written";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(".png, .pdf or .svg"), std::string::npos) << e.what();
  }
  // a directory that does not exist: refused, naming the file, nothing left behind
  for (const char* name : {"f.pdf", "f.svg"}) {
    const fs::path target = d / "missing" / name;
    try {
      write_figure(runs, FigureKind::AllFour, 400, 300, target.string());
      ADD_FAILURE() << target << " was written";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(target.string()), std::string::npos) << e.what();
    }
  }
  EXPECT_TRUE(fs::is_empty(d));
}

TEST(VectorFigures, TextIsCleanedToValidUtf8) {
  EXPECT_EQ(detail::clean_utf8("q/p ε_1 σ"), "q/p ε_1 σ");
  EXPECT_EQ(detail::clean_utf8(std::string("a\xff" "b\tc")), "a?b?c");
  EXPECT_EQ(detail::clean_utf8(std::string("cut \xce")), "cut ?");  // a code point cut short
}
