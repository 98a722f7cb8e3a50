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
#include "ovallab/protocol/compare.h"
#include "frames.h"
#include "ovallab/engine/error.h"
#include "ovallab/protocol/estimate.h"
#include "ovallab/protocol/run.h"
#include "ovallab/files/run_files.h"

namespace ovallab::cli {
namespace {

std::atomic<bool> g_interrupted{false};
extern "C" void on_sigint(int) { g_interrupted.store(true); }

using Clock = std::chrono::steady_clock;

// a progress bar on a terminal, a plain line every ten seconds otherwise
class Progress {
 public:
  explicit Progress(bool quiet) : quiet_(quiet), tty_(isatty(STDERR_FILENO) != 0) {}
  // executed: steps taken by this process (trials included); steps_left: the estimate's
  void update(const Protocol& p, const Simulation& sim, std::int64_t executed, std::int64_t steps_left) {
    if (quiet_) return;
    const auto now = Clock::now();
    const double since = std::chrono::duration<double>(now - last_).count();
    if (since < (tty_ ? 0.25 : 10.0)) return;
    const double rate = static_cast<double>(executed - last_step_) / since;
    last_ = now;
    last_step_ = executed;
    const auto& sg = sim.stress().sigma;
    const double pm = mean_stress_p(sg), qp = pm > 0 ? deviator_q(sg) / pm : 0.0;
    char eta[32] = "?";
    if (rate > 0) std::snprintf(eta, sizeof eta, "%.0f s", static_cast<double>(steps_left) / rate);
    char cycle[48] = "";
    if (!p.phase_label().empty()) std::snprintf(cycle, sizeof cycle, "cycle %d %s", p.cycle_number(), p.phase_label().c_str());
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
  const std::string dir = o.out_dir;
  std::unique_ptr<Run> run;
  if (o.resume) {
    // --set on resume: only what resume_policy.h allows, each change recorded
    Run::ResumeOptions r;
    r.threads = o.threads;
    r.overrides = o.set;
    run = Run::resume(dir, r);
  } else {
    Scene scene = load_scene(o.scene_path, o.set);
    if (o.threads > 0) scene.threads = o.threads;
    run = std::make_unique<Run>(scene, dir);
  }
  const Scene& scene = run->scene();
  const Simulation& sim = run->sim();
  const Protocol& protocol = run->protocol();

  Progress progress(o.quiet);
  // a finished run: nothing to resume, and nothing of it is written again
  if (o.resume && run->done()) {
    progress.say(dir + " holds a finished run (step " + std::to_string(sim.step_count()) + "): nothing to resume");
    return 0;
  }
  // a stop at or before where the run stands: nothing to step, and the checkpoint stays as it is
  if (o.stop_after >= 0 && sim.step_count() >= o.stop_after) {
    progress.say(dir + " is at step " + std::to_string(sim.step_count()) + ", at or past --stop-after " +
                 std::to_string(o.stop_after) + ": nothing stepped, nothing written");
    return 0;
  }
  if (o.resume)
    for (const auto& c : run->record().changes)
      if (c.step == sim.step_count()) progress.say("  from step " + std::to_string(c.step) + ": " + c.key + " " + c.from + " -> " + c.to);
  bool want_frames = o.frames && scene.output.frame_every > 0;
  if (want_frames && !FrameRecorder::available()) {
    std::fprintf(stderr, "ovallab: warning: built without the renderer (OVALLAB_RENDER=OFF): no frames\n");
    want_frames = false;
  }
  std::unique_ptr<FrameRecorder> recorder;
  if (want_frames) {
    std::filesystem::create_directories(dir + "/frames");
    FrameSettings fs_;
    fs_.width = scene.output.frame_width;
    fs_.height = scene.output.frame_height;
    fs_.layout = scene.output.frame_layout;
    // one force range for every frame, so that a movie's colours compare
    fs_.fixed_range = true;
    fs_.range_min = 0.0;
    fs_.range_max = scene.output.frame_force_max_N > 0 ? scene.output.frame_force_max_N
                                                       : 1.5 * mean_grain_force_N(scene, sim.particles());
    progress.say("frames: force colours 0 .. " + std::to_string(static_cast<long>(fs_.range_max)) +
                 " N in every frame ([output] frame_force_max_N to set)");
    recorder = std::make_unique<FrameRecorder>(fs_);
    run->on_frame = [&](const Run& r) {
      char name[64];
      std::snprintf(name, sizeof name, "/frames/frame_%05lld.png", static_cast<long long>(r.frames_written()));
      recorder->record(frame_from_run(r), dir + name);
    };
  }

  const RunEstimate estimate = estimate_run(scene, sim.particles(), sim.threads());
  std::int64_t executed = 0, preparing = 0, shear_start = -1;
  std::signal(SIGINT, on_sigint);
  const auto t0 = Clock::now();
  progress.say("ovallab run: " + scene_title(scene) + " (" + std::to_string(sim.particles().size()) + " grains, dt " +
               std::to_string(sim.dt()) + " s = " + std::to_string(sim.dt() / sim.critical_step().dt_s) +
               " of critical, " + std::to_string(sim.threads()) + " threads) -> " + dir);
  try {
    while (!run->done()) {
      run->step();
      ++executed;
      const std::int64_t step = sim.step_count();
      const Stage* current = protocol.stage();
      const bool shearing = current && !current->traits().preparation;
      if (shearing && shear_start < 0) {
        // the shear's first row (a resumed run started it before this process)
        shear_start = step;
        for (const auto& r : run->series())
          if (r.stage == protocol.state().stage) {
            shear_start = std::min(shear_start, r.step);
            break;
          }
      }
      if (!shearing) ++preparing;
      for (const auto& e : run->events())
        if (e.kind != ProtocolEvent::Kind::StageStart) progress.say("  " + e.text);
      const bool stages_done = o.stages >= 0 && protocol.state().stage >= o.stages && !run->done();
      if (g_interrupted.load() || (o.stop_after >= 0 && step >= o.stop_after) || stages_done) {
        if (stages_done) run->write_snapshot();
        run->write_checkpoint();
        if (recorder) recorder->wait();
        char took[96];
        std::snprintf(took, sizeof took, " (%lld steps stepped in %.1f s, trials included)", static_cast<long long>(executed),
                      std::chrono::duration<double>(Clock::now() - t0).count());
        progress.say("stopped at step " + std::to_string(step) + took + " with a checkpoint; continue with: ovallab run --resume " + dir);
        return g_interrupted.load() ? 130 : 0;
      }
      progress.update(protocol, sim, executed,
                      estimated_steps_left(estimate, preparing, shearing, shearing ? step - shear_start : 0));
    }
  } catch (const Error& e) {
    for (const auto& ev : run->events()) progress.say("  " + ev.text);  // what the step found before it stopped
    if (recorder) recorder->wait();
    throw Error(std::string(e.what()) + "\n  the series so far is in " + dir +
                "/series.csv; the last checkpoint (if any) in " + dir + "/checkpoint.bin");
  }
  run->finish();
  if (recorder) recorder->wait();
  const double sec = std::chrono::duration<double>(Clock::now() - t0).count();
  char rate[160];
  // steps stepped, trials included (the step count restarts with each trial)
  std::snprintf(rate, sizeof rate, "done: %lld steps stepped in %.1f s, %.3g particle-steps/s",
                static_cast<long long>(executed), sec,
                static_cast<double>(executed) * static_cast<double>(sim.particles().size()) / sec);
  progress.say(rate);

  if (o.figures && FrameRecorder::available()) {
    // the report figures, in each of [output] figure_formats
    std::vector<render::SeriesPoint> shear;
    for (const auto& r : run->series())
      if (scene.stages[static_cast<std::size_t>(r.stage)].traits().paper_figures) shear.push_back(series_point(r));
    const std::string figures = dir + "/figures/";
    const int reversals = shear.empty() ? 0 : static_cast<int>(reversal_rows(run->series(), run->series().back().stage).size());
    for (const std::string& ext : scene.output.figure_formats) {
      // the cyclic stages' Figs. 2-5
      if (!shear.empty())
        for (const auto& f : draw_figures({scene_title(scene)}, {shear}, "each", dir + "/figures", 1600, 1200, ext))
          progress.say("  figure: " + f);
      // each other stage's own figure: its kind's plots over its rows
      for (const auto& f : draw_stage_figures(scene, run->series(), figures, -1, 1600, 1200, ext)) progress.say("  figure: " + f);
      if (scene.output.energy_budget) {
        draw_energy_figure(run->series(), scene_title(scene), figures + "energy." + ext);
        progress.say("  figure: " + figures + "energy." + ext);
      }
      // the fabric: roses at the start of the shear and at each reversal, and the stress-force-
      // fabric relation over the shear
      if (!shear.empty()) {
        // a packing sheared as it was imported has no state before the shear: its roses are the
        // reversals' only (and none before the first reversal)
        const bool prepared = run->series().front().stage < first_shear_stage(scene);
        if (prepared || reversals > 0) {
          rose_figure({dir}, {scene.name}, {}, figures + "roses." + ext, std::min(3200, 480 * (reversals + (prepared ? 1 : 0))), 1040);
          progress.say("  figure: " + figures + "roses." + ext);
        }
        if (!prepared && ext == scene.output.figure_formats.front())
          progress.say("  roses: no state before the shear (the packing is sheared as imported), so no rose of it" +
                       std::string(reversals == 0 ? "; no reversal either: no roses.png" : ": drawn at the reversals"));
        figure({dir}, {scene.name}, figures + "fabric." + ext, "fabric", 1600, 700);
        progress.say("  figure: " + figures + "fabric." + ext);
      }
    }
  }
  if (want_frames) {
    progress.say("  frames: " + dir + "/frames/frame_%05d.png (" + std::to_string(run->frames_written()) + ")");
    if (!o.quiet) make_movie(dir + "/frames", 24, o.movie);
  }
  return 0;
}

}  // namespace ovallab::cli
