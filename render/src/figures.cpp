// The paper's Figs. 2-5 for several runs overlaid, and the live plots' axes.
#include <algorithm>
#include <cmath>

#include "layout.h"

namespace ovallab::render::detail {

PlotSpec series_plot(FigureKind kind, float font_px) {
  PlotSpec spec;
  spec.font_px = font_px;
  switch (kind) {
    case FigureKind::StressRatioShearStrain: spec.x_label = "shear strain γ (%)"; break;
    case FigureKind::StressRatioVolumetricStrain: spec.x_label = "volumetric strain ε_v (%)"; break;
    default: spec.x_label = "axial strain ε_1 (%)"; break;
  }
  spec.y_label = kind == FigureKind::CoordinationAxialStrain ? "coordination number Z" : "stress ratio q/p";
  return spec;
}

Point series_point(FigureKind kind, const SeriesPoint& s) {
  // strains in per cent, compression positive as in the series
  switch (kind) {
    case FigureKind::StressRatioShearStrain: return {float(100.0 * s.gamma), float(s.q_over_p)};
    case FigureKind::StressRatioVolumetricStrain: return {float(100.0 * s.eps_v), float(s.q_over_p)};
    case FigureKind::CoordinationAxialStrain: return {float(100.0 * s.eps_1), float(s.Z)};
    default: return {float(100.0 * s.eps_1), float(s.q_over_p)};
  }
}

namespace {

const char* figure_title(FigureKind kind) {
  switch (kind) {
    case FigureKind::StressRatioAxialStrain: return "Stress ratio against axial strain";
    case FigureKind::StressRatioShearStrain: return "Stress ratio against shear strain";
    case FigureKind::StressRatioVolumetricStrain: return "Stress ratio against volumetric strain";
    case FigureKind::CoordinationAxialStrain: return "Coordination number against axial strain";
    default: return "";
  }
}

void draw_one(Canvas& canvas, const std::vector<RunSeries>& runs, FigureKind kind, const PixelRect& box, float fs,
              const std::string& tag, bool title, bool legend) {
  PlotSpec spec = series_plot(kind, fs);
  spec.panel_tag = tag;
  spec.legend = legend;
  for (size_t r = 0; r < runs.size(); ++r) {
    PlotLine line;
    line.colour = to_rgba(run_colour(static_cast<int>(r)));
    line.width_px = std::max(1.5f, 0.1f * fs);
    line.label = runs[r].label.empty() ? "run " + std::to_string(r + 1) : runs[r].label;
    for (const SeriesPoint& s : runs[r].series) line.data.push_back(series_point(kind, s));
    spec.lines.push_back(std::move(line));
  }
  PixelRect plot = box;
  if (title) {
    const int th = static_cast<int>(std::lround(1.9f * fs));
    canvas.text(figure_title(kind), box.x + 0.5f * box.w, box.y + 0.35f * fs, 1.1f * fs, grey(20), Align::Centre,
                Align::Start);
    plot = {box.x, box.y + th, box.w, box.h - th};
  }
  draw_plot(canvas, plot, spec);
}

}  // namespace

PlotSpec chart_plot(const ChartPanel& panel, float fs) {
  PlotSpec spec;
  spec.font_px = fs;
  spec.x_label = panel.x_label;
  spec.y_label = panel.y_label;
  spec.log_y = panel.log_y;
  spec.log_x = panel.log_x;
  spec.legend = panel.legend;
  for (std::size_t l = 0; l < panel.lines.size(); ++l) {
    const ChartLine& c = panel.lines[l];
    PlotLine line;
    line.colour = c.muted ? grey(175) : to_rgba(run_colour(c.colour >= 0 ? c.colour : static_cast<int>(l)));
    line.width_px = std::max(1.5f, 0.1f * fs);
    line.label = c.label;
    line.dashed = c.dashed;
    for (std::size_t i = 0; i < std::min(c.x.size(), c.y.size()); ++i)
      line.data.push_back({static_cast<float>(c.x[i]), static_cast<float>(c.y[i])});
    spec.lines.push_back(std::move(line));
  }
  for (const ChartPoint& p : panel.points)
    spec.marks.push_back({{static_cast<float>(p.x), static_cast<float>(p.y)}, to_rgba(run_colour(p.colour)), p.label});
  if (panel.has_now) {
    spec.has_marker = true;
    spec.marker = {static_cast<float>(panel.now_x), static_cast<float>(panel.now_y)};
  }
  return spec;
}

void draw_chart_canvas(Canvas& canvas, const std::vector<ChartPanel>& panels, int columns, int width, int height) {
  if (panels.empty()) return;
  const int cols = std::max(1, std::min<int>(columns, static_cast<int>(panels.size())));
  const int rows = (static_cast<int>(panels.size()) + cols - 1) / cols;
  const float m = 0.02f * std::min(width, height);
  const int cw = static_cast<int>((width - 2 * m) / cols), ch = static_cast<int>((height - 2 * m) / rows);
  const float fs = std::clamp(std::min(cw, ch) / 32.0f, 10.0f, 40.0f);
  for (std::size_t k = 0; k < panels.size(); ++k) {
    const ChartPanel& panel = panels[k];
    const PixelRect box{int(m) + static_cast<int>(k % cols) * cw, int(m) + static_cast<int>(k / cols) * ch, cw, ch};
    const PlotSpec spec = chart_plot(panel, fs);
    const int th = static_cast<int>(std::lround(1.9f * fs));
    canvas.text(canvas.fitted(panel.title, 1.05f * fs, box.w - fs), box.x + 0.5f * box.w, box.y + 0.35f * fs, 1.05f * fs, grey(20), Align::Centre, Align::Start,
                false, true);
    draw_plot(canvas, {box.x, box.y + th, box.w, box.h - th}, spec);
  }
}

void draw_figure_canvas(Canvas& canvas, const std::vector<RunSeries>& runs, FigureKind kind, int width,
                        int height) {
  const float m = 0.02f * std::min(width, height);
  if (kind != FigureKind::AllFour) {
    const float fs = std::clamp(std::min(width, height) / 38.0f, 11.0f, 48.0f);
    draw_one(canvas, runs, kind, {int(m), int(m), int(width - 2 * m), int(height - 2 * m)}, fs, "", true, true);
    return;
  }
  // 2x2 panel: (a) Fig. 2, (b) Fig. 3, (c) Fig. 4, (d) Fig. 5; one legend in (a)
  const float fs = std::clamp(std::min(width, height) / 60.0f, 10.0f, 40.0f);
  static const FigureKind kinds[4] = {FigureKind::StressRatioAxialStrain, FigureKind::StressRatioShearStrain,
                                      FigureKind::StressRatioVolumetricStrain, FigureKind::CoordinationAxialStrain};
  static const char* tags[4] = {"(a)", "(b)", "(c)", "(d)"};
  const int cw = static_cast<int>((width - 2 * m) / 2), ch = static_cast<int>((height - 2 * m) / 2);
  for (int k = 0; k < 4; ++k) {
    const PixelRect box{int(m) + (k % 2) * cw, int(m) + (k / 2) * ch, cw, ch};
    draw_one(canvas, runs, kinds[k], box, fs, tags[k], false, k == 0);
  }
}

}  // namespace ovallab::render::detail
