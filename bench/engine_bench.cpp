// Particle-steps per second of a dense, sheared 8192-oval periodic packing (the paper's
// sample size) on 1 and 2 threads: median of several runs, timed side by side.
//
//   engine_bench [STEPS [RUNS [AR [CACHE_DIR [LAMMPS_DATA]]]]]
//
// CACHE_DIR keeps the prepared, sheared state (checkpoint.bin) so that repeated runs, say of
// two builds in turn, skip the minute of preparation and time the same state. LAMMPS_DATA:
// write that state of disks (AR 1) as a LAMMPS data file and stop, for bench/lammps.
// OVALLAB_FAST_PATHS=0: time the general paths (four-arc contact for disks, general cell terms)
// that EngineOptions::fast_paths replaces, to measure what each shortcut saves.
// OVALLAB_ENERGY_BUDGET=0: without the energy budget's sums (EngineOptions::energy_budget).
// OVALLAB_VECTOR_KERNELS=0: the scalar pair loop, not the AVX2 kernel (EngineOptions::vector_kernels).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "ovallab/engine/packing.h"
#include "ovallab/engine/simulation.h"
#include "ovallab/files/output.h"

using namespace ovallab;

namespace {

// atom_style sphere: id type diameter density x y z. LAMMPS takes the mass of a sphere even
// in 2d, so the density is set to give each grain ovallab's mass (disk area x thickness x
// density); fix nve/sphere disc then gives the disk's moment of inertia, m r^2 / 2
int write_lammps_data(const char* path, const Simulation& sim) {
  const auto& pt = sim.particles();
  const auto& st = sim.state();
  for (const auto& g : pt.shape)
    if (!g.disk) {
      std::fprintf(stderr, "LAMMPS has no four-arc ovals: export a disk packing (AR 1)\n");
      return 2;
    }
  const auto& H = sim.cell().H;
  std::ofstream out(path);
  out.precision(17);
  out << "ovallab engine_bench: " << pt.size() << " disks, the sheared state it times\n\n"
      << pt.size() << " atoms\n1 atom types\n\n0 " << H(0, 0) << " xlo xhi\n0 " << H(1, 1)
      << " ylo yhi\n-0.5 0.5 zlo zhi\n\nAtoms # sphere\n\n";
  for (std::size_t p = 0; p < pt.size(); ++p) {
    const Eigen::Vector2d x = sim.cell().wrapped_position(st.sx[p], st.sy[p]);
    const double r = pt.shape[p].a, sphere = 4.0 / 3.0 * M_PI * r * r * r;
    out << p + 1 << " 1 " << 2.0 * r << ' ' << pt.mass_kg[p] / sphere << ' '
        << x.x() << ' ' << x.y() << " 0\n";
  }
  std::printf("wrote %s\n", path);
  return out ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  const int steps = argc > 1 ? std::atoi(argv[1]) : 2000;
  const int repeats = argc > 2 ? std::atoi(argv[2]) : 5;
  const double aspect = argc > 3 ? std::atof(argv[3]) : 1.43;
  PackingSpec spec;  // 64 x 128 grains, the paper's grid, to 100 kPa
  spec.grid.aspect_ratio = aspect;
  const std::string cache = argc > 4 ? argv[4] : "";
  Simulation prep = compressing_packing(spec);
  if (!cache.empty() && std::filesystem::exists(cache + "/checkpoint.bin")) {
    std::printf("reading the prepared state from %s/checkpoint.bin\n", cache.c_str());
    prep.restore(read_checkpoint(cache, prep.particles(), nullptr).engine);
    start_biaxial_shear(prep, spec);
  } else {
    std::printf("preparing: 8192 ovals, AR %.2f, compressing to 100 kPa ...\n", aspect);
    prep.run(40000);
    // then shear as in the paper: friction 0.5, y strained 2e-7 per step, x held at 100 kPa
    start_biaxial_shear(prep, spec);
    prep.run(2000);
    if (!cache.empty()) {
      std::filesystem::create_directories(cache);
      Checkpoint cp;
      cp.engine = prep.save();
      cp.law = prep.material().contact_law;  // the checkpoint names the law whose history it keeps
      write_checkpoint(cache, cp, prep.particles());
    }
  }
  const auto z = coordination(prep.state(), prep.stress().n_contacts);
  std::printf("sheared state: p = %.1f kPa, Z = %.2f, %zu candidate pairs, e = %.4f\n",
              mean_stress_p(prep.stress().sigma) / 1e3, z.Z, prep.data().pairs.size(),
              void_ratio(prep.cell(), prep.particles()));
  if (argc > 5) return write_lammps_data(argv[5], prep);
  const Data snap = prep.save();
  std::printf("hardware threads: %u%s\n", std::thread::hardware_concurrency(),
              std::getenv("OVALLAB_FAST_PATHS") && std::string(std::getenv("OVALLAB_FAST_PATHS")) == "0" ? "; general paths only (OVALLAB_FAST_PATHS=0)" : "");
  std::vector<std::vector<double>> rates(2);
  std::int64_t builds[2] = {0, 0};
  for (int r = 0; r < repeats; ++r) {
    for (int threads : {1, 2}) {
      PackingSpec st = spec;
      st.threads = threads;
      st.fast_paths = !(std::getenv("OVALLAB_FAST_PATHS") && std::string(std::getenv("OVALLAB_FAST_PATHS")) == "0");
      st.energy_budget = !(std::getenv("OVALLAB_ENERGY_BUDGET") && std::string(std::getenv("OVALLAB_ENERGY_BUDGET")) == "0");
      if (const char* lanes = std::getenv("OVALLAB_LANES")) st.lanes = lanes;  // one lane, or a target
      Simulation sim = compressing_packing(st);
      start_biaxial_shear(sim, st);
      sim.restore(snap);
      const auto t0 = std::chrono::steady_clock::now();
      sim.run(steps);
      const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      rates[threads - 1].push_back(8192.0 * steps / sec);
      if (r == 0) builds[threads - 1] = sim.neighbour_stats().builds - snap.neighbours.builds;
    }
  }
  for (int t = 0; t < 2; ++t) {
    auto v = rates[t];
    std::sort(v.begin(), v.end());
    std::printf("threads %d: median %.3g particle-steps/s (min %.3g, max %.3g, %d runs of %d steps, %lld neighbour-list builds per run)\n",
                t + 1, v[v.size() / 2], v.front(), v.back(), repeats, steps, static_cast<long long>(builds[t]));
  }
  return 0;
}
