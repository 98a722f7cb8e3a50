// Headless PNG frames: rendered through OSMesa on the calling thread, encoded to PNG on a
// worker (encoding costs several times the drawing), in simulation order.
#pragma once

#include <memory>
#include <string>

#include "frame_builder.h"

namespace ovallab::cli {

struct FrameSettings {
  int width = 1920, height = 1080;
  std::string layout = "scene+plots";  // or "scene"
  std::string colour = "force";        // force, coordination, rotation, velocity
  bool strong_only = false, periodic_images = false;
  std::string colour_map = "viridis";  // viridis, magma, cividis
  bool fixed_range = false;            // else 0 .. 98th percentile
  double range_min = 0, range_max = 1; // in the quantity's unit
};

// The mean sum of the normal forces on a grain at the largest mean stress p the scene reaches
// (N): by Love-Weber, 2p = (1/(A t)) sum_c fn l, so the mean sum per grain is 4 p t (A/N) / l,
// with the area per grain A/N at a void ratio of 0.2 and a branch l = a + b; each stage kind
// says the largest p it drives the sample to (peak_mean_stress_Pa). Measured on the quick scene: 1208 N at 100 kPa
// (estimated 1224 N). The frames' colour scale is 1.5 times it.
double mean_grain_force_N(const Scene& scene, const ParticleTable& particles);

// the ffmpeg command for a frame sequence; runs it when asked and ffmpeg is on the PATH
std::string movie_command(const std::string& frames_dir, int framerate);
void make_movie(const std::string& frames_dir, int framerate, bool run);

class FrameRecorder {
 public:
  explicit FrameRecorder(const FrameSettings& s);
  ~FrameRecorder();  // waits for every queued PNG
  // renders the frame and queues frames/frame_%05d.png-style path for encoding
  void record(const render::Frame& frame, const std::string& path);
  void wait();
  static bool available();  // built with the renderer
 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Figures are written in the format of their file's extension: .png (OpenGL, as the frames),
// .pdf or .svg (cairo, vectors). The message for a file name with another extension, or "".
std::string figure_path_error(const std::string& path);

// a chart's panels as a figure, `columns` panels a row
void draw_chart(const std::vector<render::ChartPanel>& panels, int columns, int width, int height,
                const std::string& path);

// rose diagrams as a figure, `columns` roses a row, under a title
void draw_roses(const std::vector<render::RoseView>& roses, int columns, const std::string& title, int width, int height,
                const std::string& path);
// Each stage's own figure, its kind's plots over its rows, as "<stem>stageK_<type>.<ext>" (K from
// 1); the stages whose kind draws the paper's Figs. 2-5 are left to draw_figures. only_stage >= 0:
// that stage alone, into stem itself when it ends in a figure's extension. Returns the paths written.
std::vector<std::string> draw_stage_figures(const Scene& scene, const std::vector<SeriesRow>& rows, const std::string& stem,
                                            int only_stage, int width, int height, const std::string& ext = "png");

// The energy budget of a run against time: boundary work, stored, kinetic, dissipated by friction
// and by damping, and what they leave unaccounted (the residual), into path
void draw_energy_figure(const std::vector<SeriesRow>& rows, const std::string& title, const std::string& path);

// Figs. 2-5 and the 2x2 panel of a set of runs into out; returns the paths written. kind: "all",
// "2", "3", "4", "5" (out is the file) or "each" (the four and the panel into the directory out:
// fig2_qp_eps1.<ext>, ...).
std::vector<std::string> draw_figures(const std::vector<std::string>& labels,
                                      const std::vector<std::vector<render::SeriesPoint>>& series,
                                      const std::string& kind, const std::string& out, int w, int h,
                                      const std::string& ext = "png");

}  // namespace ovallab::cli
