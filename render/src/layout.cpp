#include "layout.h"
#include "rose.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace ovallab::render {

using detail::Cell;

LayoutBoxes layout_boxes(const Frame& frame, const RenderSettings& settings, int width, int height) {
  LayoutBoxes b;
  const float fs = detail::layout_font_px(settings, width, height);
  const int header_h = settings.header ? static_cast<int>(std::lround(fs * 1.9f)) : 0;
  b.header = {0, 0, width, header_h};
  const int colour_bar_room = settings.colour_bar ? static_cast<int>(std::lround(fs * 7.0f)) : 0;
  const int margin = static_cast<int>(std::lround(std::max(4.0f, fs * 0.8f)));

  // bounding box of the cell (or of the 3x3 images) in world coordinates
  const Cell cell = detail::make_cell(frame.cell);
  const double lo = settings.periodic_images ? -1.0 : 0.0, hi = settings.periodic_images ? 2.0 : 1.0;
  double wx0 = 1e300, wx1 = -1e300, wy0 = 1e300, wy1 = -1e300;
  for (double s0 : {lo, hi})
    for (double s1 : {lo, hi}) {
      const auto w = cell.to_world(s0, s1);
      wx0 = std::min(wx0, w[0]), wx1 = std::max(wx1, w[0]);
      wy0 = std::min(wy0, w[1]), wy1 = std::max(wy1, w[1]);
    }
  const double aspect = (wx1 - wx0) / (wy1 - wy0);

  // the scene panel: whole width, or the left part sized to the cell in ScenePlots
  const int avail_h = height - header_h;
  int panel_w = width;
  if (settings.layout == Layout::ScenePlots) {
    const int wanted = static_cast<int>((avail_h - 2 * margin) * aspect) + 2 * margin + colour_bar_room;
    panel_w = std::clamp(wanted, static_cast<int>(0.4 * width), static_cast<int>(0.62 * width));
  }
  const int scene_w = std::max(1, panel_w - colour_bar_room - 2 * margin), scene_h = std::max(1, avail_h - 2 * margin);
  const double scale = std::min(scene_w / (wx1 - wx0), scene_h / (wy1 - wy0));
  const double used_w = scale * (wx1 - wx0), used_h = scale * (wy1 - wy0);
  // letterbox: centre the cell in the free area
  const double left = margin + 0.5 * (scene_w - used_w), top = header_h + margin + 0.5 * (scene_h - used_h);
  b.view.scale_px_per_m = scale;
  b.view.origin_x = left - scale * wx0;
  b.view.origin_y = top + used_h + scale * wy0;
  b.scene = {static_cast<int>(std::floor(left)), static_cast<int>(std::floor(top)),
             static_cast<int>(std::ceil(used_w)), static_cast<int>(std::ceil(used_h))};
  if (settings.colour_bar) {
    const int bar_h = static_cast<int>(std::min<double>(used_h * 0.8, avail_h - 2 * margin - 2 * fs));
    b.colour_bar = {static_cast<int>(left + used_w + 1.2f * fs), static_cast<int>(top + 0.5 * (used_h - bar_h)),
                    static_cast<int>(std::lround(fs * 1.1f)), std::max(1, bar_h)};
  }
  if (settings.layout == Layout::ScenePlots) {
    // 2x2 grid on the right: q/p-eps1, q/p-gamma / q/p-epsv, Z-eps1; with roses, a third
    // column holds them beside the loops
    const int gx = panel_w, gw = width - panel_w - margin, gy = header_h + margin / 2, gh = avail_h - margin;
    const int roses = settings.roses ? static_cast<int>(std::min<std::size_t>(2, frame.roses.size())) : 0;
    const int cols = roses > 0 ? 3 : 2;
    for (int k = 0; k < 4; ++k) {
      const PixelRect outer{gx + (k % 2) * gw / cols, gy + (k / 2) * gh / 2, gw / cols, gh / 2};
      b.plot_panels.push_back(outer);
      b.plots.push_back(detail::plot_frame(outer, fs * 0.9f));
    }
    for (int k = 0; k < roses; ++k) b.roses.push_back({gx + 2 * gw / 3, gy + k * gh / 2, gw / 3, gh / 2});
  }
  return b;
}

}  // namespace ovallab::render

namespace ovallab::render::detail {

float layout_font_px(const RenderSettings& settings, int width, int height) {
  const float side = settings.layout == Layout::ScenePlots ? std::min(0.6f * width, float(height))
                                                           : std::min(float(width), float(height));
  return std::clamp(side / 52.0f, 10.0f, 40.0f);
}

namespace {

void draw_header(Canvas& canvas, const Frame& frame, const LayoutBoxes& b, float fs) {
  if (b.header.h <= 0) return;
  canvas.rect(0, 0, b.header.w, b.header.h, grey(244));
  canvas.rect(0, b.header.h - 1, b.header.w, 1, grey(205));
  char buf[256];
  std::string title = frame.title.empty() ? "ovallab" : frame.title;
  std::snprintf(buf, sizeof buf, "   step %lld   t = %.4g s", static_cast<long long>(frame.step), frame.time_s);
  std::string state = buf;
  if (!frame.stage_name.empty()) state += "   " + frame.stage_name;
  if (frame.cycle > 0 || !frame.phase.empty()) {
    state += "   cycle " + std::to_string(frame.cycle);
    if (!frame.phase.empty()) state += " (" + frame.phase + ")";
  }
  const float y = 0.5f * b.header.h;
  std::snprintf(buf, sizeof buf, "%zu grains   %zu contacts", frame.particles.size(), frame.contacts.size());
  const std::string counts = buf;
  // a long title (a scene with many overridden keys) is cut in its middle, so that it never
  // runs over the step and the counts
  const float room = b.header.w - 1.8f * fs - canvas.text_width(counts, 0.9f * fs, true);
  title = canvas.fitted(title, fs, std::max(0.0f, room - canvas.text_width(state, fs, true)));
  canvas.text(title + state, 0.6f * fs, y, fs, grey(20), Align::Start, Align::Centre, false, true);
  canvas.text(counts, b.header.w - 0.6f * fs, y, 0.9f * fs, grey(70), Align::End, Align::Centre, false, true);
}

void draw_colour_bar(Canvas& canvas, const Frame& frame, const RenderSettings& settings, const PixelRect& r,
                     float fs, bool dense) {
  if (r.w <= 0 || r.h <= 0) return;
  // the gradient in strips, bottom = range minimum
  const int strips = std::min(256, r.h);
  for (int k = 0; k < strips; ++k) {
    const float y1 = r.y + r.h - static_cast<float>(k) * r.h / strips;
    const float y0 = r.y + r.h - static_cast<float>(k + 1) * r.h / strips;
    const double t = (k + 0.5) / strips;
    const Rgba c = to_rgba(colour_map_rgb(settings.colour_map, t));
    canvas.rect(r.x, y0, r.w, y1 - y0 + 0.5f, dense ? faded(c, settings.background) : c);  // as the ovals are
  }
  canvas.rect_outline(r.x - 1, r.y - 1, r.w + 2, r.h + 2, 1.0f, grey(80));
  const ColourRange range = colour_range(frame, settings);
  int decimals = 0;
  const float tfs = 0.86f * fs;
  float widest = 0;
  for (double t : nice_ticks(range.min, range.max, std::max(2, std::min(6, r.h / int(fs * 2.5f))), &decimals)) {
    if (t < range.min - 1e-9 * (range.max - range.min) || t > range.max + 1e-9 * (range.max - range.min)) continue;
    const float y = r.y + r.h - static_cast<float>((t - range.min) / (range.max - range.min)) * r.h;
    canvas.line({float(r.x + r.w), y}, {r.x + r.w + 0.35f * fs, y}, 1.0f, grey(60));
    widest = std::max(widest, canvas.text(tick_label(t, decimals), r.x + r.w + 0.5f * fs, y, tfs, grey(30),
                                          Align::Start, Align::Centre));
  }
  canvas.text(quantity_label(settings.colour_by), r.x + r.w + 0.8f * fs + widest, r.y + 0.5f * r.h, fs, grey(30),
              Align::Centre, Align::Start, true);
}

void draw_cell(Canvas& canvas, const RenderSettings& settings, const LayoutBoxes& b, const Cell& cell) {
  auto corner = [&](double s0, double s1) {
    const auto w = cell.to_world(s0, s1);
    const auto p = b.view.to_pixel(w[0], w[1]);
    return Point{static_cast<float>(p[0]), static_cast<float>(p[1])};
  };
  if (settings.periodic_images) {
    // veil the eight images so the cell itself stands out
    Rgba veil = {static_cast<std::uint8_t>(settings.background[0] * 255), static_cast<std::uint8_t>(settings.background[1] * 255),
                 static_cast<std::uint8_t>(settings.background[2] * 255), 120};
    for (int i = -1; i <= 1; ++i)
      for (int j = -1; j <= 1; ++j) {
        if (i == 0 && j == 0) continue;
        const Point p00 = corner(i, j), p10 = corner(i + 1, j), p11 = corner(i + 1, j + 1), p01 = corner(i, j + 1);
        canvas.triangle(p00, p10, p11, veil);
        canvas.triangle(p00, p11, p01, veil);
      }
  }
  const Point c[4] = {corner(0, 0), corner(1, 0), corner(1, 1), corner(0, 1)};
  for (int k = 0; k < 4; ++k) canvas.line(c[k], c[(k + 1) % 4], 1.5f, {40, 40, 40, 255});
}

void draw_live_plots(Canvas& canvas, const Frame& frame, const LayoutBoxes& b, float fs) {
  // the plots the stage's kind asks for
  if (!frame.panels.empty()) {
    for (std::size_t k = 0; k < frame.panels.size() && k < b.plot_panels.size(); ++k)
      draw_plot(canvas, b.plot_panels[k], chart_plot(frame.panels[k], fs * 0.9f));
    return;
  }
  static const FigureKind kinds[4] = {FigureKind::StressRatioAxialStrain, FigureKind::StressRatioShearStrain,
                                      FigureKind::StressRatioVolumetricStrain, FigureKind::CoordinationAxialStrain};
  // the last five cycles in colour, earlier ones grey: loops stay apart as they drift
  int last_cycle = frame.series.empty() ? 0 : frame.series.back().cycle;
  const int first_coloured = std::max(0, last_cycle - 4);
  for (int k = 0; k < 4 && k < static_cast<int>(b.plot_panels.size()); ++k) {
    PlotSpec spec = series_plot(kinds[k], fs * 0.9f);
    for (size_t i = 0; i < frame.series.size();) {
      const int cycle = frame.series[i].cycle;
      PlotLine line;
      const bool coloured = cycle >= first_coloured;
      line.colour = coloured ? to_rgba(run_colour(cycle - first_coloured)) : grey(175);
      line.width_px = std::max(1.5f, fs * 0.11f);
      // cycles count from 1 in a cyclic stage; 0 is a stage without cycles (compression)
      if (coloured) line.label = cycle > 0 ? "cycle " + std::to_string(cycle) : frame.stage_name;
      // include the first point of the next cycle so the curve has no gap
      size_t j = i;
      while (j < frame.series.size() && frame.series[j].cycle == cycle) line.data.push_back(series_point(kinds[k], frame.series[j++]));
      if (j < frame.series.size()) line.data.push_back(series_point(kinds[k], frame.series[j]));
      spec.lines.push_back(std::move(line));
      i = j;
    }
    if (!frame.series.empty()) {
      const auto n = static_cast<std::int64_t>(frame.series.size());
      const auto now = frame.now_index >= 0 && frame.now_index < n ? frame.now_index : n - 1;
      spec.has_marker = true;
      spec.marker = series_point(kinds[k], frame.series[static_cast<std::size_t>(now)]);
    }
    spec.legend = k == 0;  // one legend: the cycles have the same colours in all four plots
    draw_plot(canvas, b.plot_panels[k], spec);
  }
}

}  // namespace

void draw_frame_overlay(Canvas& canvas, const Frame& frame, const RenderSettings& settings,
                        const LayoutBoxes& boxes, const Cell& cell, int width, int height) {
  const float fs = layout_font_px(settings, width, height);
  draw_cell(canvas, settings, boxes, cell);
  draw_header(canvas, frame, boxes, fs);
  if (settings.colour_bar)
    draw_colour_bar(canvas, frame, settings, boxes.colour_bar, fs, dense_scene(frame, boxes.view.scale_px_per_m));
  if (settings.layout == Layout::ScenePlots) draw_live_plots(canvas, frame, boxes, fs);
  for (std::size_t k = 0; k < boxes.roses.size() && k < frame.roses.size(); ++k)
    draw_rose(canvas, boxes.roses[k], frame.roses[k], fs * 0.9f);
}

}  // namespace ovallab::render::detail
