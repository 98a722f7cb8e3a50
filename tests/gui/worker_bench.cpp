// Engine throughput without a window, for comparison with ovallab-gui's own number:
//   gui_worker_bench SCENE STEPS
// prints particle-steps/s of (1) the Protocol stepped directly and (2) gui::Worker with no
// reader, over the same steps from the scene's start.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <thread>

#include "ovallab/protocol/protocol.h"
#include "worker.h"

using namespace ovallab;

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: gui_worker_bench SCENE STEPS\n");
    return 2;
  }
  const long long steps = std::atoll(argv[2]);
  {
    Scene scene = load_scene(argv[1]);
    Simulation sim = build_simulation(scene);
    Protocol protocol(scene, sim);
    std::vector<ProtocolEvent> events;
    const auto t0 = std::chrono::steady_clock::now();
    for (long long k = 0; k < steps && !protocol.done(); ++k) {
      events.clear();
      protocol.step(events);
    }
    const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("protocol directly: %lld steps, %.3g particle-steps/s (%s, %d threads)\n", steps,
                double(steps) * double(sim.particles().size()) / sec, protocol.stage_label().c_str(), sim.threads());
  }
  gui::Worker w(argv[1]);
  w.send({gui::Command::Kind::Step, 0, steps, {}});
  for (;;) {
    const auto s = w.latest();
    if (!s->panel.running && s->panel.row.step >= steps) {
      std::printf("gui::Worker alone: %lld steps, %.3g particle-steps/s\n", static_cast<long long>(s->panel.steps_done),
                  s->panel.mean_particle_steps_per_s);
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return 0;
}
