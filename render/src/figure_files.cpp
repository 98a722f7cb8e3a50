// Report figures into files: PNG through the headless OpenGL renderer, PDF and SVG through
// cairo, both from the one layout (layout.h, rose.h) drawn on their canvas.
#include "cairo_canvas.h"
#include "layout.h"
#include "ovallab/render/renderer.h"
#include "rose.h"

#include <stdexcept>

namespace ovallab::render {
namespace {

FigureFormat format_of(const std::string& path) {
  const auto f = figure_format(path);
  if (!f) throw std::runtime_error("renderer: " + path + ": a figure is written as " + kFigureExtensions);
  return *f;
}

detail::VectorFormat vector_format(FigureFormat f) {
  return f == FigureFormat::Pdf ? detail::VectorFormat::Pdf : detail::VectorFormat::Svg;
}

}  // namespace

void write_figure(const std::vector<RunSeries>& runs, FigureKind kind, int width, int height, const std::string& path) {
  const FigureFormat f = format_of(path);
  if (f == FigureFormat::Png) return render_figure_png(runs, kind, width, height, path);
  detail::write_vector([&](detail::Canvas& c) { detail::draw_figure_canvas(c, runs, kind, width, height); }, width, height,
                       vector_format(f), path);
}

void write_chart(const std::vector<ChartPanel>& panels, int columns, int width, int height, const std::string& path) {
  const FigureFormat f = format_of(path);
  if (f == FigureFormat::Png) return render_chart_png(panels, columns, width, height, path);
  detail::write_vector([&](detail::Canvas& c) { detail::draw_chart_canvas(c, panels, columns, width, height); }, width,
                       height, vector_format(f), path);
}

void write_roses(const std::vector<RoseView>& roses, int columns, const std::string& title, int width, int height,
                 const std::string& path) {
  const FigureFormat f = format_of(path);
  if (f == FigureFormat::Png) return render_roses_png(roses, columns, title, width, height, path);
  detail::write_vector([&](detail::Canvas& c) { detail::draw_rose_grid(c, roses, columns, title, width, height); }, width,
                       height, vector_format(f), path);
}

}  // namespace ovallab::render
