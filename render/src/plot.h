// Line plots on the canvas: axes frame, nice ticks, tick and axis labels, grid, series, a marked
// current point and a legend. Used by the live plots of a frame and by the report figures.
#pragma once

#include <string>
#include <vector>

#include "canvas.h"

namespace ovallab::render::detail {

struct PlotLine {
  std::vector<Point> data;  // data coordinates (already in plot units, e.g. strain in %)
  Rgba colour{0, 0, 0, 255};
  float width_px = 2.0f;
  std::string label;        // "" = not in the legend
  bool plain_label = true;  // user text: no markup
  bool dashed = false;
};

// a marked point with its label written beside it
struct PlotMark {
  Point at;
  Rgba colour{0, 0, 0, 255};
  std::string label;
};

struct PlotSpec {
  std::string x_label, y_label;  // markup, with units
  std::vector<PlotLine> lines;
  bool has_marker = false;  // the current point
  Point marker{0, 0};
  Rgba marker_colour{220, 30, 30, 255};
  std::string marker_label = "now";
  std::vector<PlotMark> marks;
  bool log_y = false;  // decades on y; values <= 0 are left out
  bool log_x = false;  // decades on x
  float font_px = 14.0f;
  bool legend = true;
  std::string panel_tag;  // e.g. "(a)", drawn at the top-left outside the frame
};

// the axes frame inside an outer box, after room for tick labels and axis labels
PixelRect plot_frame(const PixelRect& outer, float font_px);
void draw_plot(Canvas& canvas, const PixelRect& outer, const PlotSpec& spec);

// "nice" tick positions covering [lo, hi] (about target ticks), and the decimals they need
std::vector<double> nice_ticks(double lo, double hi, int target, int* decimals);
// tick label with a true minus sign and no "-0"
std::string tick_label(double v, int decimals);

}  // namespace ovallab::render::detail
