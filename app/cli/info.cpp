// ovallab info and ovallab bench: what a scene models and costs, and how fast it runs.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <thread>

#include "commands.h"
#include "ovallab/engine/error.h"
#include "ovallab/protocol/estimate.h"
#include "ovallab/files/fabric_io.h"
#include "ovallab/protocol/protocol.h"
#include "ovallab/files/run_files.h"

namespace ovallab::cli {

namespace {

void print_anisotropy(const char* name, const Anisotropy& a) {
  std::printf("  %-4s %7.4f  at %6.1f deg  (along y %+7.4f)\n", name, a.a, a.theta_deg, a.along_y());
}

void print_network(const char* name, const NetworkFabric& n) {
  std::printf("%s: %lld contacts, mean f_n %.4g N, phi = [%.4f %.4f; %.4f %.4f]\n", name, static_cast<long long>(n.contacts),
              n.mean_fn, n.phi(0, 0), n.phi(0, 1), n.phi(1, 0), n.phi(1, 1));
  print_anisotropy("a_c", n.c);
  print_anisotropy("a_n", n.n);
  print_anisotropy("a_t", n.t);
  print_anisotropy("a_l", n.l);
  std::printf("  (a_c + a_n + a_t + a_l)_yy / 2 = %+.4f\n", n.qp_fabric());
}

// the last state of a run directory: its last series row and the fabric of its last snapshot
int info_run(const std::string& dir) {
  const RunFiles run = read_run_files(dir);
  const Scene& scene = run.scene;
  const auto& rows = run.series;
  const std::vector<long long> steps = snapshot_steps(dir);
  // the last whole snapshot: a run killed while writing one leaves it without its later files
  long long last = -1, partial = -1;
  for (auto s = steps.rbegin(); s != steps.rend() && last < 0; ++s) {
    const std::string d = dir + "/snapshots/" + std::to_string(*s);
    bool whole = true;
    for (const char* f : {"particles.csv", "contacts.csv", "cell.json"}) whole = whole && std::filesystem::exists(d + "/" + f);
    (whole ? last : partial) = *s;
  }
  std::printf("# run %s: %s, %zu grains%s\n", dir.c_str(), scene.name.c_str(), build_sample(scene).particles.size(),
              run.complete ? "" : (" (incomplete: " + run.incomplete + ")").c_str());
  if (!rows.empty()) {
    const SeriesRow& r = rows.back();
    std::printf("last row        step %lld, stage %d, cycle %d %s\n", static_cast<long long>(r.step), r.stage + 1, r.cycle,
                r.phase.c_str());
    std::printf("state           e = %.5f, Z = %.3f, Z_mech = %.3f, p = %.2f kPa, q/p = %+.4f, eps_1 = %+.4f %%, eps_v = %+.4f %%\n",
                r.void_ratio, r.Z, r.Z_mech, r.p_Pa / 1e3, r.q_over_p, 100 * r.eps_1, 100 * r.eps_v);
  }
  // what its test stages found (result.json, written at the run's end)
  for (const StageResults& res : read_results(dir)) {
    std::printf("results         stage %d (%s):", res.stage + 1, res.type.c_str());
    for (const auto& [name, value] : res.values) std::printf(" %s = %.6g", name.c_str(), value);
    std::printf("\n");
  }
  if (last < 0) {
    std::printf("no snapshot yet: no fabric\n");
    return 0;
  }
  if (partial > last)
    std::printf("note: snapshot %lld is not whole (a run stopped while writing it; ovallab run --resume %s writes it again)\n",
                partial, dir.c_str());
  const std::string snap = dir + "/snapshots/" + std::to_string(last);
  const SnapshotFabricInput in = read_snapshot_fabric_input(snap);
  const Fabric f = fabric_of(in.contacts, in.grains);
  std::printf("\n# fabric of the last snapshot, %s\n# (a_c = 2 (phi_1 - phi_2); a single chain: phi = diag(1, 0), a_c = 2; "
              "directions from x; docs/fabric.md)\n", snap.c_str());
  print_network("all contacts", f.all);
  print_network("strong (f_n > mean)", f.strong);
  print_network("weak", f.weak);
  std::printf("long axes: %lld grains, phi_p = [%.4f %.4f; %.4f %.4f]\n", static_cast<long long>(f.oriented_grains),
              f.phi_p(0, 0), f.phi_p(0, 1), f.phi_p(1, 0), f.phi_p(1, 1));
  print_anisotropy("a_p", f.p);
  return 0;
}

}  // namespace

int info(const std::string& path) {
  if (std::filesystem::is_directory(path)) {
    if (!std::filesystem::exists(path + "/scene.toml"))
      throw Error("'" + path + "' is a directory but not a run directory (no scene.toml): give a scene file or a run directory");
    return info_run(path);
  }
  const Scene scene = load_scene(path);
  std::printf("# resolved scene (every default filled in)\n%s\n", scene_to_toml(scene).c_str());
  const Sample sample = build_sample(scene);
  const CriticalStep crit = critical_time_step(sample.particles, scene.material);
  const double dt = resolved_time_step(scene, sample.particles);
  std::printf("# time step\n");
  std::printf("critical step   %.4g s (translation %.4g s, rotation %.4g s, grain %d)\n", crit.dt_s,
              crit.translation_s, crit.rotation_s, crit.grain);
  std::printf("dt              %.4g s = %.3f of critical%s\n", dt, dt / crit.dt_s,
              dt > crit.dt_s ? "  ** UNSTABLE: refused unless [time] force_unstable = true" :
              dt > 0.3 * crit.dt_s ? "  (above 0.3 of critical: expect noisy contacts)" : "");
  // what the scene turns on
  bool disks = true;
  for (const auto& s : sample.particles.shape) disks = disks && s.disk;
  std::printf("\n# what this scene models\n");
  std::printf("grains          %zu %s\n", sample.particles.size(), disks ? "disks (disk contact path)" : "ovals (four-arc contact)");
  std::printf("damping         %s, coefficient %g\n", damping_info(scene.material.damping).description,
              scene.material.damping_coefficient);
  // the law and its own keys, as its file declares them (laws.h)
  with_law(scene.material.law(), [&](auto law) {
    using Law = decltype(law);
    std::printf("contact law     %s: %s", Law::kName, Law::kDescription);
    const char* sep = "; ";
    for (const auto& k : Law::kKeys) {
      std::printf("%s%s = %g%s%s", sep, k.name, scene.material.template params<Law>().*k.member, *k.unit ? " " : "", k.unit);
      sep = ", ";
    }
    std::printf("; %d doubles of history per pair\n", static_cast<int>(std::size(Law::kSlots)));
  });
  for (const auto& st : scene.stages)
    std::printf("stage           %s\n", std::visit([&](const auto& k) { return k.describe(st.name); }, st.params).c_str());
  const auto& o = scene.output;
  std::printf("output          series every %lld steps; snapshots %s%s; checkpoints every %lld steps; frames %s\n",
              static_cast<long long>(o.series_every),
              o.snapshot_every ? ("every " + std::to_string(o.snapshot_every) + " steps").c_str() : "at reversals and stage ends",
              o.vtk ? " (+VTK)" : "", static_cast<long long>(o.checkpoint_every),
              o.frame_every ? ("every " + std::to_string(o.frame_every) + " steps, " + std::to_string(o.frame_width) + "x" +
                               std::to_string(o.frame_height) + " " + o.frame_layout).c_str()
                            : "off");
  // the shear is counted; a preparation ends at equilibrium, so it is estimated (estimate.h)
  const RunEstimate est = estimate_run(scene, sample.particles, scene.threads);
  std::printf("\n# cost (%d threads; the preparation ends at equilibrium, so its steps are an estimate)\n", scene.threads);
  // a shear that reverses at a stress only: no step of it can be counted
  const bool uncounted = est.open_ended_stages > 0 && est.shear_steps == 0;
  if (uncounted)
    std::printf("shear           not known in advance: it reverses at a stress, so its steps are what the packing "
                "takes (the run time below is the preparation's)\n");
  else
    std::printf("shear           %lld steps%s%s\n", static_cast<long long>(est.shear_steps),
                est.shear_steps ? " (counted from the amplitude and cycles)" : "",
                est.open_ended_stages > 0 ? ", and stages that reverse at a stress, not known in advance (not counted)" : "");
  std::printf("preparation     ~%lld steps (seen on this kind of scene: %lld .. %lld)%s\n",
              static_cast<long long>(est.preparation_steps), static_cast<long long>(est.preparation_low),
              static_cast<long long>(est.preparation_high),
              est.trials > 1 ? (", " + std::to_string(static_cast<int>(est.trials)) + " target-void-ratio trials").c_str() : "");
  const double g = static_cast<double>(est.grains);
  const std::string shear_s = uncounted ? std::string("shear not counted")
                                  : "shear ~" + std::to_string(std::lround(g * static_cast<double>(est.shear_steps) / est.shear_rate)) + " s";
  std::printf("run time        ~%.0f s (%.0f .. %.0f s)%s: preparation ~%.0f s, %s, at ~%.2g particle-steps/s "
              "sheared, %.2g preparing\n", est.seconds(), est.seconds_low(), est.seconds_high(),
              est.open_ended_stages > 0 ? " and the stages that reverse at a stress" : "",
              g * static_cast<double>(est.preparation_steps) / est.preparation_rate, shear_s.c_str(), est.shear_rate,
              est.preparation_rate);
  // what run refuses before its first step (a cell too narrow for its grains, an unstable dt),
  // info refuses too, after showing what it could
  build_simulation(scene);
  return 0;
}

}  // namespace ovallab::cli
