// The ovallab renderer: draws a Frame (ovals, force chains, periodic cell, plots) or a report
// figure with OpenGL 3.3 core into the currently bound framebuffer.
//
// The same Renderer works on an OSMesa context (headless frames, see OsmesaContext) and on a
// GLFW window (see glfw_hook.h); only context creation differs. Pixel coordinates in this header
// have their origin at the top-left corner of the image, x to the right, y down.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ovallab/render/frame.h"
#include "ovallab/render/gl_loader.h"

namespace ovallab::render {

// The per-particle quantity that colours the ovals.
enum class ColourQuantity {
  NormalForceSum,    // ParticleView::fn_sum_N (N)
  Coordination,      // ParticleView::n_contacts (contacts)
  AngularVelocity,   // ParticleView::omega_rad_s (rad/s), auto range symmetric about 0
  FluctuatingSpeed,  // |(vx_fluct, vy_fluct)| (m/s)
};

// Perceptually uniform colour maps (matplotlib's 256-entry tables).
enum class ColourMap { Viridis, Magma, Cividis };

enum class Layout {
  Scene,       // the cell alone, with a colour bar and a one-line header
  ScenePlots,  // the scene on the left, the four plots in a 2x2 grid on the right
};

// How force chains are coloured. Dark (default): one near-black colour, so chains read over every
// colour of the oval map and do not compete with it; width alone carries the force. ByForce: the
// chain colour map over 0 .. 98th percentile of fn.
enum class ChainColour { Dark, ByForce };

// The paper's report figures (Figs. 2-5), and all four in a 2x2 panel.
enum class FigureKind {
  StressRatioAxialStrain,       // Fig. 2: q/p against eps_1
  StressRatioShearStrain,       // Fig. 3: q/p against gamma
  StressRatioVolumetricStrain,  // Fig. 4: q/p against eps_v
  CoordinationAxialStrain,      // Fig. 5: Z against eps_1
  AllFour,                      // 2x2 panel of Figs. 2-5
};

struct RenderSettings {
  ColourQuantity colour_by = ColourQuantity::NormalForceSum;
  ColourMap colour_map = ColourMap::Viridis;
  bool auto_range = true;   // true: 0 .. 98th percentile of the quantity
  double range_min = 0.0;   // fixed range, in the quantity's unit (used when !auto_range)
  double range_max = 1.0;
  bool draw_ovals = true;
  bool draw_chains = true;
  bool strong_chains_only = false;  // only chains with fn > <fn> (the strong network)
  double chain_width_px = 2.0;      // width of a chain carrying the mean normal force (px)
  double chain_max_width_px = 7.0;  // widths are capped here (px)
  ChainColour chain_colour = ChainColour::Dark;
  ColourMap chain_colour_map = ColourMap::Magma;  // used when chain_colour == ByForce
  bool periodic_images = false;  // draw the 3x3 periodic images around the cell
  Layout layout = Layout::Scene;
  std::array<float, 3> background = {1.0f, 1.0f, 1.0f};  // linear 0..1 RGB
  bool colour_bar = true;
  bool header = true;
  bool roses = true;  // ScenePlots: the frame's roses in a third column beside the plots
};

// One run of a report figure.
struct RunSeries {
  std::string label;
  std::vector<SeriesPoint> series;
};

struct PixelRect {
  int x = 0, y = 0, w = 0, h = 0;  // top-left corner and size (px)
  bool contains(double px, double py) const { return px >= x && px < x + w && py >= y && py < y + h; }
};

// Where world coordinates (m) land in the image: px = origin_x + scale * x,
// py = origin_y - scale * y (pixel centres are at integer + 0.5).
struct SceneView {
  double scale_px_per_m = 1.0;
  double origin_x = 0.0, origin_y = 0.0;
  std::array<double, 2> to_pixel(double x, double y) const {
    return {origin_x + scale_px_per_m * x, origin_y - scale_px_per_m * y};
  }
};

// The boxes of a layout, for tests and for GUIs that put widgets around the scene.
struct LayoutBoxes {
  PixelRect header;
  PixelRect scene;       // letterboxed cell (or 3x3 cells) plus margin
  PixelRect colour_bar;  // the gradient itself
  std::vector<PixelRect> plots;        // axes frames: q/p-eps1, q/p-gamma, q/p-epsv, Z-eps1
  std::vector<PixelRect> plot_panels;  // the same plots with their tick and axis labels
  std::vector<PixelRect> roses;        // the rose panels (ScenePlots with roses)
  SceneView view;
};

struct ColourRange {
  double min = 0.0, max = 1.0;
};

LayoutBoxes layout_boxes(const Frame& frame, const RenderSettings& settings, int width, int height);
// The range the ovals are coloured over (auto or fixed).
ColourRange colour_range(const Frame& frame, const RenderSettings& settings);
// The colour map's RGB (0..255) at t in [0, 1] (clamped), linearly interpolated in the table.
std::array<std::uint8_t, 3> colour_map_rgb(ColourMap map, double t);
// The qualitative colour of run k in report figures (Okabe-Ito palette, cycling).
std::array<std::uint8_t, 3> run_colour(int k);

class Renderer {
 public:
  // Needs a current OpenGL 3.3 core context; loads its functions through get_proc.
  // Throws std::runtime_error when a function is missing or a shader fails to compile.
  explicit Renderer(GlLoader get_proc);
  ~Renderer();
  Renderer(Renderer&&) noexcept;
  Renderer& operator=(Renderer&&) noexcept;

  // Draws the frame into the bound framebuffer, viewport (0, 0, width, height).
  void draw(const Frame& frame, const RenderSettings& settings, int width, int height);
  // Draws a report figure (white background, one colour per run, legend).
  void draw_figure(const std::vector<RunSeries>& runs, FigureKind kind, int width, int height);
  // panels in a grid of `columns`
  void draw_chart(const std::vector<ChartPanel>& panels, int columns, int width, int height);
  // rose diagrams in a grid of `columns`, with a title over the whole figure
  void draw_roses(const std::vector<RoseView>& roses, int columns, const std::string& title, int width, int height);
  // The bound framebuffer as top-row-first RGBA8, width * height * 4 bytes.
  std::vector<std::uint8_t> read_pixels(int width, int height);
  // Waits until the GL has finished drawing (for timing; read_pixels waits anyway).
  void finish();
  // The first GL error since the last call, as text, or "" (glGetError drained).
  std::string gl_error();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Writes top-row-first RGBA8 as PNG through a temporary file (path + ".tmp", then renamed), so a
// crash never leaves a truncated PNG. Throws std::runtime_error on failure.
void write_png(const std::string& path, int width, int height, const std::vector<std::uint8_t>& rgba);

// Draws a frame with a process-wide OSMesa context and renderer (created on first use, reused,
// resized as needed; calls are serialised) and writes it as PNG.
void render_frame_png(const Frame& frame, const RenderSettings& settings, int width, int height,
                      const std::string& path);
// Same for a report figure.
void render_chart_png(const std::vector<ChartPanel>& panels, int columns, int width, int height,
                      const std::string& path);
void render_figure_png(const std::vector<RunSeries>& runs, FigureKind kind, int width, int height,
                       const std::string& path);
void render_roses_png(const std::vector<RoseView>& roses, int columns, const std::string& title, int width, int height,
                      const std::string& path);

// The formats a report figure is written in, named by the file's extension: .png drawn with
// OpenGL (the pixels of the functions above, of the frames and of the GUI), .pdf and .svg drawn
// with cairo from the same layout (vectors; text stays text: PDF text, SVG <text> elements).
enum class FigureFormat { Png, Pdf, Svg };
inline constexpr const char* kFigureExtensions = ".png, .pdf or .svg";
// the format of path's extension (lower case), or nullopt
inline std::optional<FigureFormat> figure_format(const std::string& path) {
  const auto ends = [&](const char* e) { return path.size() > 4 && path.compare(path.size() - 4, 4, e) == 0; };
  if (ends(".png")) return FigureFormat::Png;
  if (ends(".pdf")) return FigureFormat::Pdf;
  if (ends(".svg")) return FigureFormat::Svg;
  return std::nullopt;
}
// A report figure into path in the format of its extension (std::runtime_error for another).
// A PDF or SVG page is 0.75 pt a pixel: 1600 x 1200 px make a page of 1200 x 900 pt.
void write_figure(const std::vector<RunSeries>& runs, FigureKind kind, int width, int height, const std::string& path);
void write_chart(const std::vector<ChartPanel>& panels, int columns, int width, int height, const std::string& path);
void write_roses(const std::vector<RoseView>& roses, int columns, const std::string& title, int width, int height,
                 const std::string& path);

}  // namespace ovallab::render
