// Layouts of a frame (header, scene, colour bar, live plots) and of report figures, drawn on the
// canvas around and over the scene layers.
#pragma once

#include "canvas.h"
#include "periodic.h"
#include "plot.h"

namespace ovallab::render::detail {

// base font size (px) of a layout, from the image size
float layout_font_px(const RenderSettings& settings, int width, int height);

// overlays of a frame: image dimming, cell outline, header, colour bar, plots
void draw_frame_overlay(Canvas& canvas, const Frame& frame, const RenderSettings& settings,
                        const LayoutBoxes& boxes, const Cell& cell, int width, int height);

// the four quantities of the paper's Figs. 2-5: axis labels and values of one series point
PlotSpec series_plot(FigureKind kind, float font_px);
Point series_point(FigureKind kind, const SeriesPoint& s);

// a chart panel as a plot at font size fs
PlotSpec chart_plot(const ChartPanel& panel, float fs);
// a chart's panels over the whole image
void draw_chart_canvas(Canvas& canvas, const std::vector<ChartPanel>& panels, int columns, int width, int height);

// a report figure over the whole image
void draw_figure_canvas(Canvas& canvas, const std::vector<RunSeries>& runs, FigureKind kind, int width,
                        int height);

}  // namespace ovallab::render::detail
