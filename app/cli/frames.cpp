#include "frames.h"

#include <algorithm>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <filesystem>
#include <mutex>
#include <thread>

#include "ovallab/engine/error.h"
#include "ovallab/files/output.h"
#include "ovallab/render/renderer.h"  // figure_format (inline): known without the renderer too
#ifdef OVALLAB_HAVE_RENDER
#include "ovallab/render/osmesa_context.h"
#endif

namespace ovallab::cli {

double mean_grain_force_N(const Scene& scene, const ParticleTable& particles) {
  double p = 0.0;
  for (const auto& st : scene.stages)
    p = std::max(p, std::visit([](const auto& k) { return k.peak_mean_stress_Pa(); }, st.params));
  const double n = static_cast<double>(particles.size());
  double branch = 0.0;
  for (const auto& s : particles.shape) branch += s.a + s.b;
  branch /= n;
  const double area_per_grain = 1.2 * particles.total_area() / n;
  return 4.0 * p * scene.material.thickness_m * area_per_grain / branch;
}

std::string movie_command(const std::string& frames_dir, int framerate) {
  // the directory is the user's --out: quoted, so that no path runs as a command
  return "ffmpeg -y -framerate " + std::to_string(framerate) + " -i " + shell_quote(frames_dir + "/frame_%05d.png") +
         " -c:v libx264 -pix_fmt yuv420p " + shell_quote(frames_dir + "/movie.mp4");
}

void make_movie(const std::string& frames_dir, int framerate, bool run) {
  const std::string cmd = movie_command(frames_dir, framerate);
  std::printf("  movie: %s\n", cmd.c_str());
  if (!run) return;
  if (std::system("command -v ffmpeg > /dev/null 2>&1") != 0) {
    std::printf("  (ffmpeg is not installed: apt-get install ffmpeg, then run the command above)\n");
    return;
  }
  if (std::system((cmd + " -loglevel error").c_str()) != 0) throw Error("ffmpeg failed: " + cmd);
  std::printf("  wrote %s/movie.mp4\n", frames_dir.c_str());
}

#ifdef OVALLAB_HAVE_RENDER
namespace {

render::RenderSettings to_render(const FrameSettings& s) {
  render::RenderSettings r;
  r.layout = s.layout == "scene" ? render::Layout::Scene : render::Layout::ScenePlots;
  if (s.colour == "coordination") r.colour_by = render::ColourQuantity::Coordination;
  else if (s.colour == "rotation") r.colour_by = render::ColourQuantity::AngularVelocity;
  else if (s.colour == "velocity") r.colour_by = render::ColourQuantity::FluctuatingSpeed;
  else if (s.colour != "force") throw Error("unknown colour '" + s.colour + "': use force, coordination, rotation or velocity");
  r.strong_chains_only = s.strong_only;
  r.periodic_images = s.periodic_images;
  if (s.colour_map == "magma") r.colour_map = render::ColourMap::Magma;
  else if (s.colour_map == "cividis") r.colour_map = render::ColourMap::Cividis;
  else if (s.colour_map != "viridis") throw Error("unknown colour map '" + s.colour_map + "': use viridis, magma or cividis");
  if (s.fixed_range) {
    if (!(s.range_max > s.range_min)) throw Error("colour range: give MIN < MAX");
    r.auto_range = false;
    r.range_min = s.range_min;
    r.range_max = s.range_max;
  }
  return r;
}

}  // namespace

struct FrameRecorder::Impl {
  FrameSettings settings;
  render::RenderSettings render_settings;
  render::OsmesaContext context;
  render::Renderer renderer;
  std::mutex mutex;
  std::condition_variable changed;
  std::deque<std::pair<std::string, std::vector<std::uint8_t>>> queue;
  bool stop = false;
  std::string failure;
  std::thread encoder;

  explicit Impl(const FrameSettings& s)
      : settings(s), render_settings(to_render(s)), context(s.width, s.height),
        renderer(render::OsmesaContext::loader()) {
    encoder = std::thread([this] { encode_loop(); });
  }
  ~Impl() {
    {
      std::lock_guard<std::mutex> lock(mutex);
      stop = true;
    }
    changed.notify_all();
    encoder.join();
  }
  void encode_loop() {
    for (;;) {
      std::pair<std::string, std::vector<std::uint8_t>> job;
      {
        std::unique_lock<std::mutex> lock(mutex);
        changed.wait(lock, [&] { return stop || !queue.empty(); });
        if (queue.empty()) return;
        job = std::move(queue.front());
        queue.pop_front();
      }
      changed.notify_all();
      try {
        render::write_png(job.first, settings.width, settings.height, job.second);
      } catch (const std::exception& e) {
        std::lock_guard<std::mutex> lock(mutex);
        failure = e.what();
      }
    }
  }
};

FrameRecorder::FrameRecorder(const FrameSettings& s) : impl_(std::make_unique<Impl>(s)) {}
FrameRecorder::~FrameRecorder() = default;
bool FrameRecorder::available() { return true; }

void FrameRecorder::record(const render::Frame& frame, const std::string& path) {
  impl_->context.make_current();
  impl_->renderer.draw(frame, impl_->render_settings, impl_->settings.width, impl_->settings.height);
  std::vector<std::uint8_t> pixels = impl_->context.read_pixels();
  std::unique_lock<std::mutex> lock(impl_->mutex);
  if (!impl_->failure.empty()) throw Error("writing a frame failed: " + impl_->failure);
  // a short queue bounds memory; the run waits for the encoder rather than dropping frames
  impl_->changed.wait(lock, [&] { return impl_->queue.size() < 4; });
  impl_->queue.emplace_back(path, std::move(pixels));
  lock.unlock();
  impl_->changed.notify_all();
}

void FrameRecorder::wait() {
  std::unique_lock<std::mutex> lock(impl_->mutex);
  impl_->changed.wait(lock, [&] { return impl_->queue.empty(); });
}

void draw_chart(const std::vector<render::ChartPanel>& panels, int columns, int width, int height,
                const std::string& path) {
  render::write_chart(panels, columns, width, height, path);
}

void draw_roses(const std::vector<render::RoseView>& roses, int columns, const std::string& title, int width, int height,
                const std::string& path) {
  render::write_roses(roses, columns, title, width, height, path);
}

void draw_energy_figure(const std::vector<SeriesRow>& rows, const std::string& title, const std::string& path) {
  render::ChartPanel energy, residual;
  const SeriesRow last = rows.empty() ? SeriesRow{} : rows.back();
  char head[200];
  std::snprintf(head, sizeof head, "%s: energy budget (residual %+.2g of the work at the end)", title.c_str(),
                last.energy_residual);
  energy.title = head;
  energy.x_label = "time t (s)";
  energy.y_label = "energy (J)";
  const auto line = [&](const char* label, auto value) {
    render::ChartLine l;
    l.label = label;
    for (const auto& r : rows) {
      l.x.push_back(r.time_s);
      l.y.push_back(value(r));
    }
    energy.lines.push_back(std::move(l));
  };
  line("boundary work W", [](const SeriesRow& r) { return r.work_J; });
  line("stored in the springs U", [](const SeriesRow& r) { return r.elastic_J; });
  line("kinetic K", [](const SeriesRow& r) { return r.ke_J; });
  line("friction", [](const SeriesRow& r) { return r.friction_J; });
  line("damping", [](const SeriesRow& r) { return r.local_damping_J + r.dashpot_J + r.global_damping_J; });
  residual.title = "what the budget does not account for";
  residual.x_label = "time t (s)";
  residual.y_label = "(W - U - K - D) / W";
  render::ChartLine l;
  l.label = "";
  for (const auto& r : rows) {
    l.x.push_back(r.time_s);
    l.y.push_back(r.energy_residual);
  }
  residual.lines.push_back(std::move(l));
  draw_chart({energy, residual}, 2, 1600, 700, path);
}

std::vector<std::string> draw_figures(const std::vector<std::string>& labels,
                                      const std::vector<std::vector<render::SeriesPoint>>& series,
                                      const std::string& kind, const std::string& out, int w, int h,
                                      const std::string& ext) {
  std::vector<render::RunSeries> runs;
  for (std::size_t k = 0; k < labels.size(); ++k) runs.push_back({labels[k], series[k]});
  const std::pair<render::FigureKind, const char*> all[] = {
      {render::FigureKind::StressRatioAxialStrain, "fig2_qp_eps1"},
      {render::FigureKind::StressRatioShearStrain, "fig3_qp_gamma"},
      {render::FigureKind::StressRatioVolumetricStrain, "fig4_qp_epsv"},
      {render::FigureKind::CoordinationAxialStrain, "fig5_Z_eps1"},
      {render::FigureKind::AllFour, "figs2-5"}};
  std::vector<std::string> written;
  if (kind == "each") {
    std::filesystem::create_directories(out);
    for (const auto& [k, name] : all) {
      const std::string path = out + "/" + name + "." + ext;
      render::write_figure(runs, k, w, h, path);
      written.push_back(path);
    }
    return written;
  }
  render::FigureKind k;
  if (kind == "all") k = render::FigureKind::AllFour;
  else if (kind == "2") k = render::FigureKind::StressRatioAxialStrain;
  else if (kind == "3") k = render::FigureKind::StressRatioShearStrain;
  else if (kind == "4") k = render::FigureKind::StressRatioVolumetricStrain;
  else if (kind == "5") k = render::FigureKind::CoordinationAxialStrain;
  else throw Error("unknown figure kind '" + kind + "': use all, 2, 3, 4 or 5");
  render::write_figure(runs, k, w, h, out);
  written.push_back(out);
  return written;
}
#else
struct FrameRecorder::Impl {};
FrameRecorder::FrameRecorder(const FrameSettings&) {
  throw Error("this ovallab was built without the renderer (OVALLAB_RENDER=OFF): no frames");
}
FrameRecorder::~FrameRecorder() = default;
bool FrameRecorder::available() { return false; }
void FrameRecorder::record(const render::Frame&, const std::string&) {}
void FrameRecorder::wait() {}
void draw_chart(const std::vector<render::ChartPanel>&, int, int, int, const std::string&) {
  throw Error("this ovallab was built without the renderer (OVALLAB_RENDER=OFF): no figures");
}
void draw_energy_figure(const std::vector<SeriesRow>&, const std::string&, const std::string&) {
  throw Error("this ovallab was built without the renderer (OVALLAB_RENDER=OFF): no figures");
}
void draw_roses(const std::vector<render::RoseView>&, int, const std::string&, int, int, const std::string&) {
  throw Error("this ovallab was built without the renderer (OVALLAB_RENDER=OFF): no figures");
}
std::vector<std::string> draw_figures(const std::vector<std::string>&, const std::vector<std::vector<render::SeriesPoint>>&,
                                      const std::string&, const std::string&, int, int, const std::string&) {
  throw Error("this ovallab was built without the renderer (OVALLAB_RENDER=OFF): no figures");
}
#endif

std::string figure_path_error(const std::string& path) {
  if (render::figure_format(path)) return "";
  return "--out " + path + ": a figure is written as PNG, PDF or SVG, the format named by the file's extension: "
         "give a file name ending in " + render::kFigureExtensions;
}

std::vector<std::string> draw_stage_figures(const Scene& scene, const std::vector<SeriesRow>& rows, const std::string& stem,
                                            int only_stage, int width, int height, const std::string& ext) {
  std::vector<std::string> out;
  for (std::size_t k = 0; k < scene.stages.size(); ++k) {
    const Stage& st = scene.stages[k];
    if (only_stage >= 0 && static_cast<int>(k) != only_stage) continue;
    if (only_stage < 0 && st.traits().paper_figures) continue;
    const std::vector<SeriesRow> stage_rows = rows_of_stage(rows, static_cast<int>(k));
    if (stage_rows.empty()) continue;
    const bool one_file = only_stage >= 0 && figure_path_error(stem).empty();
    const std::string path = one_file ? stem : stem + "stage" + std::to_string(k + 1) + "_" + st.type() + "." + ext;
    if (const auto parent = std::filesystem::path(path).parent_path(); !parent.empty()) std::filesystem::create_directories(parent);
    std::vector<render::ChartPanel> panels =
        stage_panels(stage_plots(scene, static_cast<int>(k), stage_rows), stage_rows, st.traits().cyclic, false);
    if (!panels.empty()) panels.front().title = scene_title(scene) + ", stage " + std::to_string(k + 1) + ": " + panels.front().title;
    draw_chart(panels, 2, width, height, path);
    out.push_back(path);
  }
  return out;
}

}  // namespace ovallab::cli
