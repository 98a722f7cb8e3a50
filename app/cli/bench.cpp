// ovallab bench: particle-steps per second on a scene's sheared state, on 1 and 2 threads, and
// with --tile K on K x K copies of it (the scaling curve: the same state at K^2 times the size,
// made in seconds instead of a preparation of hours). Reports the median of several runs, the
// grains, pairs and contacts, the engine's bytes per grain and per pair, and the process's peak
// memory. Speed is measured here and in bench/, never in timed tests.
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <thread>

#include "commands.h"
#include "ovallab/engine/error.h"
#include "ovallab/protocol/output.h"
#include "ovallab/protocol/run.h"

namespace ovallab::cli {
namespace {

// the scene's state 1000 steps into its first cyclic stage, from the cache when it holds one
struct Prepared {
  Scene scene;
  Simulation::Snapshot snapshot;
  ProtocolState protocol;
};

Prepared prepare(const BenchOptions& o) {
  Prepared p{load_scene(o.scene_path, o.set), {}, {}};
  Run run(p.scene);
  const std::string cached = o.cache_dir.empty() ? "" : o.cache_dir + "/checkpoint.bin";
  if (!cached.empty() && std::filesystem::exists(cached)) {
    std::fprintf(stderr, "reading the prepared state from %s\n", cached.c_str());
    const Checkpoint c = read_checkpoint(o.cache_dir, run.sim().particles(), &p.scene);
    p.snapshot = c.engine;
    p.protocol = c.protocol;
    return p;
  }
  std::fprintf(stderr, "preparing the sheared state of %s ...\n", scene_title(p.scene).c_str());
  const auto shearing = [&] {
    const Stage* s = run.protocol().stage();
    return s && s->is<CyclicShearStage>() && run.protocol().state().started;
  };
  while (!run.done() && !shearing()) run.step();
  if (run.done()) throw Error(p.scene.path + ": the scene has no cyclic_shear stage to benchmark");
  for (int k = 0; k < 1000 && !run.done(); ++k) run.step();  // into the shear
  p.snapshot = run.sim().save();
  p.protocol = run.protocol().state();
  if (!o.cache_dir.empty()) {
    std::filesystem::create_directories(o.cache_dir);
    Checkpoint c;
    c.engine = p.snapshot;
    c.protocol = p.protocol;
    write_checkpoint(o.cache_dir, c, run.sim().particles());
    std::fprintf(stderr, "kept the prepared state in %s\n", cached.c_str());
  }
  return p;
}

double peak_rss_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;  // kB on Linux
}

}  // namespace

int bench(const BenchOptions& o) {
  const Prepared prep = prepare(o);
  // the tile as the protocol left it: its control, friction and damping
  Scene one = prep.scene;
  one.threads = 1;
  Simulation tile = build_simulation(one);
  Protocol protocol(one, tile);
  tile.restore(prep.snapshot);
  protocol.resume(prep.protocol);
  std::printf("scene %s: %zu grains, Z = %.2f, %zu candidate pairs; machine: %u hardware threads\n",
              scene_title(prep.scene).c_str(), tile.particles().size(),
              coordination(tile.state(), tile.stress().n_contacts).Z, tile.pairs().size(), std::thread::hardware_concurrency());
  std::printf("| tiles | grains | pairs | contacts | engine bytes/grain | bytes/pair | threads | particle-steps/s (median) | min .. max | builds/1000 steps | peak RSS (MB) |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|\n");
  std::vector<int> tiles = o.tiles.empty() ? std::vector<int>{1} : o.tiles;
  for (const int k : tiles) {
    for (const int threads : o.threads) {
      std::vector<double> rates;
      std::size_t grains = 0, pairs = 0, contacts = 0, bytes = 0;
      double builds = 0;
      for (int r = 0; r < o.repeats; ++r) {
        EngineOptions eo;
        eo.threads = threads;
        // 1 x 1 is the tile itself, rebuilt the same way, so every size is timed alike
        Simulation sim = Simulation::tiled(tile, k, eo);
        sim.evaluate();  // the tiled state's first evaluation is not timed
        const std::int64_t b0 = sim.neighbour_stats().builds;
        const auto t0 = std::chrono::steady_clock::now();
        sim.run(o.steps);
        const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        rates.push_back(static_cast<double>(o.steps) * static_cast<double>(sim.particles().size()) / sec);
        grains = sim.particles().size();
        pairs = sim.pairs().size();
        contacts = static_cast<std::size_t>(sim.stress().n_contacts);
        bytes = sim.memory_bytes();
        builds = 1000.0 * static_cast<double>(sim.neighbour_stats().builds - b0) / o.steps;
      }
      std::sort(rates.begin(), rates.end());
      std::printf("| %dx%d | %zu | %zu | %zu | %.0f | %.0f | %d | %.3g | %.3g .. %.3g | %.1f | %.0f |\n", k, k, grains, pairs,
                  contacts, static_cast<double>(bytes) / static_cast<double>(grains),
                  static_cast<double>(bytes) / static_cast<double>(std::max<std::size_t>(1, pairs)), threads,
                  rates[rates.size() / 2], rates.front(), rates.back(), builds, peak_rss_mb());
      std::fflush(stdout);
    }
  }
  std::printf("(%d runs of %d steps each; engine bytes by capacity of its arrays, pairs included, per grain and per pair)\n",
              o.repeats, o.steps);
  return 0;
}

}  // namespace ovallab::cli
