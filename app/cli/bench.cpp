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
#include <functional>
#include <thread>

#include "commands.h"
#include "frame_builder.h"
#include "ovallab/engine/error.h"
#include "ovallab/engine/grain_order.h"
#include "ovallab/files/output.h"
#include "ovallab/protocol/run.h"
#ifdef OVALLAB_HAVE_RENDER
#include "ovallab/render/osmesa_context.h"
#include "ovallab/render/renderer.h"
#endif

namespace ovallab::cli {
namespace {

// the scene's state 1000 steps into its first cyclic stage, from the cache when it holds one
struct Prepared {
  Scene scene;
  Data snapshot;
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
    return s && !s->traits().preparation && run.protocol().state().started;
  };
  while (!run.done() && !shearing()) run.step();
  if (run.done()) throw Error(p.scene.path + ": the scene has no stage after its preparation to benchmark");
  for (int k = 0; k < 1000 && !run.done(); ++k) run.step();  // into the shear
  p.snapshot = run.sim().save();
  p.protocol = run.protocol().state();
  if (!o.cache_dir.empty()) {
    std::filesystem::create_directories(o.cache_dir);
    Checkpoint c;
    c.engine = p.snapshot;
    c.law = run.sim().material().contact_law;
    c.protocol = p.protocol;
    write_checkpoint(o.cache_dir, c, run.sim().particles());
    std::fprintf(stderr, "kept the prepared state in %s\n", cached.c_str());
  }
  return p;
}

// the size of every file under dir (MB)
double megabytes_under(const std::string& dir) {
  std::uintmax_t b = 0;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir))
    if (e.is_regular_file()) b += e.file_size();
  return static_cast<double>(b) / 1e6;
}

// one snapshot of the tiled state in every form, each timed (written, synced and renamed) into
// a directory of its own under `dir`
void time_snapshot_forms(const Simulation& sim, const std::string& name, const std::string& dir) {
  struct Form {
    const char* name;
    const char* files;
    std::function<void(const std::string&)> write;
  };
  const std::vector<Form> forms = {
      {"csv", "particles.csv, contacts.csv", [&](const std::string& d) { write_snapshot_csv(d, sim); }},
      {"xml", "grains.vtu, contacts.vtu, cell.vtu, snapshots.pvd", [&](const std::string& d) { write_snapshot_vtk(d, sim, VtkForm::Xml); }},
      {"xml+zlib", "the same, zlib level 1", [&](const std::string& d) { write_snapshot_vtk(d, sim, VtkForm::XmlZlib); }},
      {"legacy", "grains.vtk (ASCII)", [&](const std::string& d) { write_snapshot_vtk(d, sim, VtkForm::Legacy); }},
  };
  std::printf("\nsnapshot of %zu grains and %lld contacts (%s tiles), into %s:\n", sim.particles().size(),
              static_cast<long long>(sim.stress().n_contacts), name.c_str(), dir.c_str());
  std::printf("| form | files | MB | write (s) | bytes/grain |\n|---|---|---|---|---|\n");
  for (const auto& f : forms) {
    const std::string d = dir + "/tiles" + name + "-" + f.name;
    std::filesystem::remove_all(d);
    std::filesystem::create_directories(d);
    const auto t0 = std::chrono::steady_clock::now();
    f.write(d);
    const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double mb = megabytes_under(d);
    std::printf("| %s | %s | %.1f | %.2f | %.0f |\n", f.name, f.files, mb, sec, 1e6 * mb / static_cast<double>(sim.particles().size()));
    std::fflush(stdout);
  }
}

// a frame of the tiled state, the grains alone at the given size, timed: the frame built from
// the engine, drawn (GL finished), read back and encoded
void time_frame(Simulation& sim, const Scene& scene, const Prepared& prep, const std::string& name,
                const BenchOptions& o) {
#ifdef OVALLAB_HAVE_RENDER
  Protocol protocol(scene, sim);  // for the frame's labels
  protocol.resume(prep.protocol);
  using clock = std::chrono::steady_clock;
  const auto seconds = [](clock::time_point a, clock::time_point b) { return std::chrono::duration<double>(b - a).count(); };
  const auto t0 = clock::now();
  render::Frame frame = frame_from_simulation(sim, protocol, {}, scene_title(scene) + ", " + name + " tiles");
  const auto t1 = clock::now();
  render::RenderSettings rs;
  rs.layout = render::Layout::Scene;
  rs.strong_chains_only = o.frame_strong_only;
  render::OsmesaContext context(o.frame_width, o.frame_height);
  render::Renderer renderer(render::OsmesaContext::loader());
  renderer.draw(frame, rs, o.frame_width, o.frame_height);  // the first draw compiles shaders and sizes buffers
  renderer.finish();
  const auto t2 = clock::now();
  renderer.draw(frame, rs, o.frame_width, o.frame_height);
  renderer.finish();
  const auto t3 = clock::now();
  const std::vector<std::uint8_t> rgba = renderer.read_pixels(o.frame_width, o.frame_height);
  const auto t4 = clock::now();
  std::filesystem::create_directories(o.frame_dir);
  const std::string path = o.frame_dir + "/tiles" + name + ".png";
  render::write_png(path, o.frame_width, o.frame_height, rgba);
  const auto t5 = clock::now();
  std::printf("frame %s (%dx%d, %zu ovals, %zu chains): build %.2f s, first draw %.2f s, draw %.2f s, read-back %.2f s, PNG %.2f s\n",
              path.c_str(), o.frame_width, o.frame_height, frame.particles.size(), frame.contacts.size(), seconds(t0, t1),
              seconds(t1, t2), seconds(t2, t3), seconds(t3, t4), seconds(t4, t5));
  std::fflush(stdout);
#else
  (void)sim, (void)scene, (void)prep, (void)name, (void)o;
  throw Error("bench --frame: this ovallab was built without the renderer (OVALLAB_RENDER=OFF)");
#endif
}

// the state in the asked grain order (docs/speed.md): the tiles' own, along a Hilbert curve, or
// shuffled (seed 1)
Simulation in_order(Simulation sim, const std::string& order, const EngineOptions& eo) {
  if (order == "hilbert") return Simulation::reordered(sim, hilbert_order(sim.state()), eo);
  if (order == "shuffled") return Simulation::reordered(sim, shuffled_order(sim.particles().size(), 1), eo);
  return sim;
}

double peak_rss_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;  // kB on Linux
}

}  // namespace

int bench(const BenchOptions& o) {
  std::vector<std::pair<int, int>> tiles;  // read before the preparation, which can take minutes
  for (const auto& t : o.tiles) tiles.push_back(tile_counts(t));
  if (tiles.empty()) tiles.push_back({1, 1});
  const Prepared prep = prepare(o);
  // the tile as the protocol left it: its control, friction and damping
  Scene one = prep.scene;
  one.threads = 1;
  Simulation tile = build_simulation(one);
  Protocol protocol(one, tile);
  tile.restore(prep.snapshot);
  protocol.resume(prep.protocol);
  std::printf("scene %s: %zu grains, Z = %.2f, %zu candidate pairs; machine: %u hardware threads, %s\n",
              scene_title(prep.scene).c_str(), tile.particles().size(),
              coordination(tile.state(), tile.stress().n_contacts).Z, tile.data().pairs.size(), std::thread::hardware_concurrency(),
              (std::string("lanes ") + tile.lane_target() + " (" + std::to_string(tile.lanes()) + " doubles)").c_str());
  std::printf("| tiles | grains | pairs | contacts | engine bytes/grain | bytes/pair | threads | particle-steps/s (median) | min .. max | builds/1000 steps | peak RSS (MB) | grain order | pair gap | lanes |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const auto& [kx, ky] : tiles) {
    const std::string name = std::to_string(kx) + "x" + std::to_string(ky);
    const std::vector<std::string> lane_list = o.lanes.empty() ? std::vector<std::string>{""} : o.lanes;
    for (const std::string& lanes : lane_list)
    for (const std::string& order : o.orders)
    for (const int threads : o.threads) {
      std::vector<double> rates;
      std::size_t grains = 0, pairs = 0, contacts = 0, bytes = 0;
      double builds = 0, gap = 0;
      std::string lane_name;
      for (int r = 0; r < o.repeats; ++r) {
        EngineOptions eo;
        eo.threads = threads;
        eo.lanes = lanes;
        // 1 x 1 is the tile itself, rebuilt the same way, so every size is timed alike
        Simulation sim = in_order(Simulation::tiled(tile, kx, ky, eo), order, eo);
        sim.evaluate();  // the tiled state's first evaluation is not timed
        gap = mean_pair_gap(sim.data().pairs);
        const std::int64_t b0 = sim.neighbour_stats().builds;
        const auto t0 = std::chrono::steady_clock::now();
        sim.run(o.steps);
        const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        rates.push_back(static_cast<double>(o.steps) * static_cast<double>(sim.particles().size()) / sec);
        grains = sim.particles().size();
        pairs = sim.data().pairs.size();
        contacts = static_cast<std::size_t>(sim.stress().n_contacts);
        bytes = sim.memory_bytes();
        lane_name = sim.lane_target();
        builds = 1000.0 * static_cast<double>(sim.neighbour_stats().builds - b0) / o.steps;
      }
      std::sort(rates.begin(), rates.end());
      std::printf("| %s | %zu | %zu | %zu | %.0f | %.0f | %d | %.3g | %.3g .. %.3g | %.1f | %.0f | %s | %.0f | %s |\n", name.c_str(), grains,
                  pairs, contacts, static_cast<double>(bytes) / static_cast<double>(grains),
                  static_cast<double>(bytes) / static_cast<double>(std::max<std::size_t>(1, pairs)), threads,
                  rates[rates.size() / 2], rates.front(), rates.back(), builds, peak_rss_mb(), order.c_str(), gap, lane_name.c_str());
      std::fflush(stdout);
    }
    if (!o.snapshot_dir.empty() || !o.frame_dir.empty()) {
      EngineOptions eo;
      eo.threads = o.threads.back();
      Simulation sim = Simulation::tiled(tile, kx, ky, eo);
      sim.evaluate();
      if (!o.snapshot_dir.empty()) time_snapshot_forms(sim, name, o.snapshot_dir);
      if (!o.frame_dir.empty()) time_frame(sim, one, prep, name, o);
    }
  }
  std::printf("(%d runs of %d steps each; engine bytes by capacity of its arrays, pairs included, per grain and per pair; "
              "pair gap: the mean distance in memory, in grains, between the two grains of a candidate pair)\n",
              o.repeats, o.steps);
  return 0;
}

}  // namespace ovallab::cli
