// ovallab run: a scene's protocol headless, with a progress bar, series, snapshots,
// checkpoints (resumable bit-exactly), frames and the report figures.
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "commands.h"
#include "frames.h"
#include "ovallab/engine/error.h"
#include "ovallab/protocol/output.h"

namespace ovallab::cli {
namespace {

std::atomic<bool> g_interrupted{false};
extern "C" void on_sigint(int) { g_interrupted.store(true); }

using Clock = std::chrono::steady_clock;

// a progress bar on a terminal, a plain line every ten seconds otherwise
class Progress {
 public:
  explicit Progress(bool quiet) : quiet_(quiet), tty_(isatty(STDERR_FILENO) != 0) {}
  void update(const Protocol& p, const Simulation& sim, std::int64_t steps_total_estimate) {
    if (quiet_) return;
    const auto now = Clock::now();
    const double since = std::chrono::duration<double>(now - last_).count();
    if (since < (tty_ ? 0.25 : 10.0)) return;
    const double rate = static_cast<double>(sim.step_count() - last_step_) / since;
    last_ = now;
    last_step_ = sim.step_count();
    const auto& sg = sim.stress().sigma;
    const double pm = mean_stress_p(sg), qp = pm > 0 ? deviator_q(sg) / pm : 0.0;
    char eta[32] = "?";
    if (steps_total_estimate > sim.step_count() && rate > 0)
      std::snprintf(eta, sizeof eta, "%.0f s", (steps_total_estimate - sim.step_count()) / rate);
    char cycle[48] = "";
    if (!p.phase_label().empty()) std::snprintf(cycle, sizeof cycle, "cycle %d %s", p.state().cycle + 1, p.phase_label().c_str());
    std::fprintf(stderr, "%s%-24s %-17s step %9lld  eps_1 %+.4f%%  q/p %+.3f  p %7.1f kPa  %.2g p-steps/s  left ~%s%s",
                 tty_ ? "\r" : "", p.stage_label().c_str(), cycle, static_cast<long long>(sim.step_count()),
                 100 * p.eps_1(), qp, pm / 1e3, rate * static_cast<double>(sim.particles().size()), eta,
                 tty_ ? "   " : "\n");
    std::fflush(stderr);
    dirty_ = tty_;
  }
  // a message on its own line, after the bar
  void say(const std::string& s) {
    if (quiet_) return;
    if (dirty_) std::fprintf(stderr, "\n");
    dirty_ = false;
    std::fprintf(stderr, "%s\n", s.c_str());
  }
 private:
  bool quiet_, tty_, dirty_ = false;
  Clock::time_point last_ = Clock::now();
  std::int64_t last_step_ = 0;
};

}  // namespace

int run(const RunOptions& o) {
  namespace fs = std::filesystem;
  const std::string dir = o.out_dir;
  Scene scene;
  if (o.resume) {
    if (!fs::exists(dir + "/scene.toml"))
      throw Error("'" + dir + "' holds no run to resume (scene.toml is missing); start one with ovallab run SCENE --out " + dir);
    scene = load_scene(dir + "/scene.toml");
  } else {
    scene = load_scene(o.scene_path);
    if (fs::exists(dir + "/series.csv") || fs::exists(dir + "/checkpoint.bin"))
      throw Error("'" + dir + "' already holds a run; continue it with ovallab run --resume " + dir +
                  ", or choose another --out (nothing was overwritten)");
    // a relative import path stays valid from the run directory's copy of the scene
    if (!scene.import_csv.empty() && fs::path(scene.import_csv).is_relative())
      scene.import_csv = fs::absolute(fs::path(scene.path).parent_path() / scene.import_csv).string();
  }
  if (o.threads > 0) scene.threads = o.threads;
  fs::create_directories(dir);
  Simulation sim = build_simulation(scene);
  Protocol protocol(scene, sim);
  Checkpoint start;
  if (o.resume) {
    start = read_checkpoint(dir);
    sim.restore(start.engine);
    protocol.resume(start.protocol);
  } else {
    write_file_atomic(dir + "/scene.toml", scene_to_toml(scene));
    write_manifest(dir, scene, sim);
  }
  SeriesWriter series(dir + "/series.csv", o.resume, start.series_bytes);

  bool want_frames = o.frames && scene.output.frame_every > 0;
  if (want_frames && !FrameRecorder::available()) {
    std::fprintf(stderr, "ovallab: warning: built without the renderer (OVALLAB_RENDER=OFF): no frames\n");
    want_frames = false;
  }
  std::unique_ptr<FrameRecorder> recorder;
  if (want_frames) {
    fs::create_directories(dir + "/frames");
    FrameSettings fs_;
    fs_.width = scene.output.frame_width;
    fs_.height = scene.output.frame_height;
    fs_.layout = scene.output.frame_layout;
    recorder = std::make_unique<FrameRecorder>(fs_);
  }
  std::int64_t frames = start.frames_written;
  // the plotted series: kept in memory for frames and figures (re-read on resume)
  std::vector<render::SeriesPoint> points =
      o.resume ? read_series_csv(dir + "/series.csv") : std::vector<render::SeriesPoint>{};

  Progress progress(o.quiet);
  const std::int64_t total = estimated_steps(scene, 60000);
  std::signal(SIGINT, on_sigint);
  std::vector<ProtocolEvent> events;
  auto checkpoint = [&] {
    Checkpoint c;
    c.engine = sim.save();
    c.protocol = protocol.state();
    c.series_bytes = series.bytes();
    c.frames_written = frames;
    write_checkpoint(dir, c);
  };
  auto snapshot = [&] { write_snapshot(dir, sim, protocol, scene.output.vtk); };
  const auto t0 = Clock::now();
  const std::int64_t step0 = sim.step_count();
  progress.say("ovallab run: " + scene.name + " (" + std::to_string(sim.particles().size()) + " grains, dt " +
               std::to_string(sim.dt()) + " s = " + std::to_string(sim.dt() / sim.critical_step().dt_s) +
               " of critical, " + std::to_string(sim.threads()) + " threads) -> " + dir);
  try {
    while (!protocol.done()) {
      events.clear();
      protocol.step(events);
      const std::int64_t step = sim.step_count();
      for (const auto& e : events) {
        if (e.kind == ProtocolEvent::Kind::StageStart) continue;
        if (e.kind == ProtocolEvent::Kind::Restart) {
          // a target-void-ratio trial restarts from the initial sample (first stage only):
          // the series keeps the trial that is under way
          series.truncate(static_cast<std::int64_t>(series_header().size() + 1));
          points.clear();
        }
        progress.say("  " + e.text);
        if (scene.output.snapshot_every == 0 &&
            (e.kind == ProtocolEvent::Kind::Reversal || e.kind == ProtocolEvent::Kind::StageEnd))
          snapshot();
      }
      if (step % scene.output.series_every == 0) {
        const SeriesRow row = protocol.measure();
        series.append(row);
        points.push_back(series_point(row));
      }
      if (scene.output.snapshot_every > 0 && step % scene.output.snapshot_every == 0) snapshot();
      if (recorder && step % scene.output.frame_every == 0) {
        char name[64];
        std::snprintf(name, sizeof name, "/frames/frame_%05lld.png", static_cast<long long>(frames++));
        recorder->record(frame_from_simulation(sim, protocol, stage_points(points, protocol.state().stage), scene.name),
                         dir + name);
      }
      if (step % scene.output.checkpoint_every == 0) checkpoint();
      const bool stages_done = o.stages >= 0 && protocol.state().stage >= o.stages && !protocol.done();
      if (g_interrupted.load() || (o.stop_after >= 0 && step >= o.stop_after) || stages_done) {
        if (stages_done) snapshot();
        checkpoint();
        if (recorder) recorder->wait();
        progress.say("stopped at step " + std::to_string(step) + " with a checkpoint; continue with: ovallab run --resume " + dir);
        return g_interrupted.load() ? 130 : 0;
      }
      progress.update(protocol, sim, total);
    }
  } catch (const Error& e) {
    for (const auto& ev : events) progress.say("  " + ev.text);  // what the step found before it stopped
    series.bytes();  // flush what is written
    if (recorder) recorder->wait();
    throw Error(std::string(e.what()) + "\n  the series so far is in " + dir +
                "/series.csv; the last checkpoint (if any) in " + dir + "/checkpoint.bin");
  }
  checkpoint();
  snapshot();
  if (recorder) recorder->wait();
  const double sec = std::chrono::duration<double>(Clock::now() - t0).count();
  char rate[160];
  std::snprintf(rate, sizeof rate, "done: %lld steps in %.1f s, %.3g particle-steps/s",
                static_cast<long long>(sim.step_count() - step0), sec,
                static_cast<double>(sim.step_count() - step0) * static_cast<double>(sim.particles().size()) / sec);
  progress.say(rate);

  if (o.figures && FrameRecorder::available()) {
    // the report figures of the cyclic stages
    std::vector<render::SeriesPoint> shear;
    for (const auto& p : points)
      if (scene.stages[static_cast<std::size_t>(p.stage)].kind == Stage::Kind::CyclicShear) shear.push_back(p);
    for (const auto& f : draw_figures({scene.name}, {shear}, "each", dir + "/figures", 1600, 1200))
      progress.say("  figure: " + f);
  }
  if (want_frames) {
    progress.say("  frames: " + dir + "/frames/frame_%05d.png (" + std::to_string(frames) + ")");
    if (!o.quiet) make_movie(dir + "/frames", 24, o.movie);
  }
  return 0;
}

}  // namespace ovallab::cli
