// The history's cost, measured (docs/gui.md): bytes a kept state takes per grain, the engine's
// rate with and without keyframes, and the latency of going back (not a test).
//   gui_history_bench SCENE RUN_DIR TILE STEPS EVERY
// opens RUN_DIR (a run of SCENE, e.g. 1000 steps into the shear) tiled TILE (K or KXxKY),
// steps STEPS with a keyframe every EVERY steps and without any, then seeks back: to a kept
// state, to the step before the next one (EVERY - 1 steps re-stepped), and coarsely (the
// kept state at once), each from send to publish.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>

#include "worker.h"

using namespace ovallab;
using Clock = std::chrono::steady_clock;

namespace {

std::shared_ptr<const gui::Snapshot> wait(const gui::Worker& w, std::int64_t step) {
  for (;;) {
    auto s = w.latest();
    if (!s->panel.running && s->timeline.seeking_to < 0 && s->timeline.cursor == step) return s;
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
}

// a Step's end, watched through the step counter: a reader polling the snapshots would have
// the worker build a frame 30 times a second, which a window does not ask for
std::shared_ptr<const gui::Snapshot> wait_steps(const gui::Worker& w, std::int64_t steps, std::int64_t step) {
  while (w.steps_done() < steps) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  return wait(w, step);
}

std::unique_ptr<gui::Worker> open(const char* scene, const char* dir, const char* tile, double mb, std::int64_t every) {
  gui::Start s = gui::Start::scene(scene);
  s.open(dir);
  if (std::string(tile) != "1") s.tile(tile);
  gui::WorkerSettings ws;
  ws.history_mb = mb;
  ws.history_every = every;
  return std::make_unique<gui::Worker>(std::move(s), ws);
}

// ms from sending the seek to the snapshot of the step published
double seek_ms(gui::Worker& w, std::int64_t step, bool exact, std::int64_t expect) {
  const auto t0 = Clock::now();
  w.send({gui::Command::Kind::Seek, exact ? 1.0 : 0.0, step, {}});
  wait(w, expect);
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 6) {
    std::fprintf(stderr, "usage: gui_history_bench SCENE RUN_DIR TILE STEPS EVERY\n");
    return 2;
  }
  const std::int64_t steps = std::atoll(argv[4]), every = std::atoll(argv[5]);
  double rate_off = 0;
  {
    auto w = open(argv[1], argv[2], argv[3], 0, every);
    const std::int64_t start = w->latest()->panel.row.step;
    w->send({gui::Command::Kind::Step, 0, steps, {}});
    rate_off = wait_steps(*w, steps, start + steps)->panel.mean_particle_steps_per_s;
  }
  auto w = open(argv[1], argv[2], argv[3], 1 << 20, every);
  const auto s0 = w->latest();
  const std::int64_t start = s0->panel.row.step, grains = s0->panel.n_particles;
  w->send({gui::Command::Kind::Step, 0, steps, {}});
  const auto s = wait_steps(*w, steps, start + steps);
  const gui::TimelineNumbers& t = s->timeline;
  const double per_state = double(t.history_bytes) / double(t.keyframes.size());
  std::printf("%lld grains, %lld steps from step %lld, a keyframe every %lld steps (%zu kept)\n", static_cast<long long>(grains),
              static_cast<long long>(steps), static_cast<long long>(start), static_cast<long long>(every), t.keyframes.size());
  std::printf("  a kept state: %.1f MB, %.0f bytes a grain\n", per_state / 1048576.0, per_state / double(grains));
  std::printf("  engine: %.3g particle-steps/s with the keyframes, %.3g without (%.3f)\n", s->panel.mean_particle_steps_per_s,
              rate_off, s->panel.mean_particle_steps_per_s / rate_off);
  // back to kept states and between them, each from the newest state
  const std::int64_t kf = t.keyframes[t.keyframes.size() / 2];
  const std::int64_t head = start + steps;
  const double to_kept = seek_ms(*w, kf, true, kf);
  seek_ms(*w, head, true, head);
  const double worst = seek_ms(*w, kf + every - 1, true, kf + every - 1);
  const std::int64_t worst_steps = w->latest()->timeline.last_seek_steps;
  seek_ms(*w, head, true, head);
  const double coarse = seek_ms(*w, kf + every / 2, false, kf);
  std::printf("  seek to a kept state: %.0f ms; to the step before the next (%lld steps re-stepped): %.0f ms; "
              "dragging (the kept state at once): %.0f ms\n",
              to_kept, static_cast<long long>(worst_steps), worst, coarse);
  return 0;
}
