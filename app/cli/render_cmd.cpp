// ovallab render and ovallab figure: pictures from saved runs, without re-running.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "commands.h"
#include "frames.h"
#include "ovallab/engine/error.h"
#include "ovallab/protocol/compare.h"
#include "ovallab/files/fabric_io.h"
#include "ovallab/files/run_files.h"
#include "ovallab/protocol/scene.h"
#include "ovallab/protocol/shear_measures.h"

namespace ovallab::cli {
namespace {

// the rows of a run's stages that draw the paper's figures (their kinds say so)
std::vector<render::SeriesPoint> shear_points(const RunFiles& run) {
  std::vector<render::SeriesPoint> out;
  for (const auto& r : run.series)
    if (run.scene.stages[static_cast<std::size_t>(r.stage)].traits().paper_figures) out.push_back(series_point(r));
  return out;
}

// the 98th percentile of the grains' force sums of a frame
double force_percentile(const render::Frame& f) {
  std::vector<double> v;
  for (const auto& p : f.particles) v.push_back(p.fn_sum_N);
  if (v.empty()) return 0.0;
  const std::size_t k = static_cast<std::size_t>(0.98 * static_cast<double>(v.size() - 1));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

}  // namespace

int render_snapshots(const std::string& run_dir, const FrameSettings& settings, bool movie) {
  namespace fs = std::filesystem;
  const fs::path snaps = fs::path(run_dir) / "snapshots";
  if (!fs::is_directory(snaps)) throw Error("'" + run_dir + "' has no snapshots/ directory: is it an ovallab run?");
  const std::vector<long long> steps = snapshot_steps(run_dir);
  if (steps.empty()) throw Error("'" + snaps.string() + "' holds no snapshots yet");
  FrameSettings s = settings;
  s.width += s.width % 2;  // even sizes for ffmpeg's yuv420p
  s.height += s.height % 2;
  const RunFiles run = read_run_files(run_dir);
  const std::string name = scene_title(run.scene);
  const std::vector<SeriesRow>& rows = run.series;
  const Scene& scene = run.scene;
  const auto frame_at = [&](long long step) {
    std::vector<SeriesRow> upto;
    for (const auto& r : rows)
      if (r.step <= step) upto.push_back(r);
    const int stage = upto.empty() ? 0 : std::min<int>(upto.back().stage, static_cast<int>(scene.stages.size()) - 1);
    render::Frame f = frame_from_snapshot((snaps / std::to_string(step)).string(), stage_points(series_points(upto), stage), name);
    // the stage kind's own plots, up to the snapshot
    const Stage& st = scene.stages[static_cast<std::size_t>(stage)];
    const std::vector<SeriesRow> stage_rows = rows_of_stage(upto, stage);
    if (!st.traits().paper_figures) f.panels = stage_panels(stage_plots(scene, stage, stage_rows), stage_rows, st.traits().cyclic, true);
    return f;
  };
  // one colour range for the whole movie, so that its colours compare from frame to frame
  if (!s.fixed_range && s.colour == "force") {
    double top = 0.0;
    for (long long step : steps) top = std::max(top, force_percentile(frame_at(step)));
    s.fixed_range = top > 0;
    s.range_min = 0.0;
    s.range_max = top;
    std::printf("force colours: 0 .. %.4g N for every frame (the largest 98th percentile; --range to set)\n", top);
  }
  FrameRecorder rec(s);
  const std::string out = run_dir + "/rendered";
  fs::create_directories(out);
  int k = 0;
  for (long long step : steps) {
    char file[64];
    std::snprintf(file, sizeof file, "/frame_%05d.png", k++);
    rec.record(frame_at(step), out + file);
  }
  rec.wait();
  std::printf("%d frames (one per snapshot) in %s/frame_%%05d.png\n", k, out.c_str());
  make_movie(out, 4, movie);
  return 0;
}

int compare(const std::string& a, const std::string& b) {
  const RunFiles ra = read_run_files(a), rb = read_run_files(b);
  const int shear = first_test_stage(ra.scene);
  if (shear < 0) throw Error(a + "/scene.toml has no stage after its preparation to compare");
  const auto k = static_cast<std::size_t>(shear);
  if (k >= rb.scene.stages.size() || rb.scene.stages[k].params.index() != ra.scene.stages[k].params.index())
    throw Error(b + "/scene.toml has no " + ra.scene.stages[k].type() + " stage " + std::to_string(shear + 1) + " (the one of " +
                a + "): the runs follow other protocols");
  CurveErrors e;
  try {
    e = compare_shear(ra.series, rb.series, shear, ra.complete, rb.complete);
  } catch (const Error& err) {
    std::string why = std::string(err.what()) + " (" + a + "/series.csv against " + b + "/series.csv";
    for (const RunFiles* r : {&ra, &rb})
      if (!r->complete) why += "; " + r->dir + " is incomplete: " + r->incomplete;
    throw Error(why + ")");
  }
  std::printf("%s against %s, %d half cycles, %d points:\n", b.c_str(), a.c_str(), e.half_cycles, e.points);
  std::printf("q/p(eps_1)   RMS %.4g  max %.4g\nZ(eps_1)     RMS %.4g  max %.4g\neps_v(eps_1) RMS %.4g  max %.4g\n"
              "at reversals: q/p %.4g, Z %.4g (largest differences, over %d reversals both runs reached)\n",
              e.qp_rms, e.qp_max, e.Z_rms, e.Z_max, e.epsv_rms, e.epsv_max, e.qp_reversal_max, e.Z_reversal_max, e.reversals);
  for (const RunFiles* r : {&ra, &rb})
    if (!r->complete)
      std::printf("note: run %s (%s) is incomplete: %s; compared over what it holds, its last half cycle partial\n",
                  r == &ra ? "A" : "B", r->dir.c_str(), r->incomplete.c_str());
  return 0;
}

int rose_figure(const std::vector<std::string>& run_dirs, const std::vector<std::string>& labels,
                const std::vector<std::string>& at, const std::string& out, int width, int height) {
  std::vector<render::RoseView> roses;
  std::size_t per_run = 0;
  for (std::size_t r = 0; r < run_dirs.size(); ++r) {
    const std::string& dir = run_dirs[r];
    const RunFiles run = read_run_files(dir);
    const std::string name = r < labels.size() ? labels[r] : scene_title(run.scene);
    const auto& rows = run.series;
    const int shear = first_shear_stage(run.scene);
    const auto steps = snapshot_steps(dir);
    if (steps.empty()) throw Error("run '" + dir + "' has no snapshots yet: no roses to draw");
    // the snapshot of each moment asked for: the prepared state, or the end of half cycle k
    std::vector<std::pair<std::string, long long>> when;
    const auto reversals = shear >= 0 ? reversal_rows(rows, shear, run.complete) : std::vector<SeriesRow>{};
    std::vector<std::string> asked = at;
    if (asked.empty()) {
      // the prepared state where there is one: a packing sheared as it was imported has none
      if (std::any_of(rows.begin(), rows.end(), [&](const SeriesRow& row) { return row.stage < shear; })) asked.push_back("start");
      for (std::size_t k = 0; k < reversals.size(); ++k) asked.push_back(std::to_string(k + 1));
      if (asked.empty()) throw Error("run '" + dir + "' has no state before its shear and no reversal yet: no roses to draw");
    }
    for (const auto& a : asked) {
      if (a == "start") {
        long long step = -1;
        for (const auto& row : rows)
          if (row.stage < shear) step = row.step;
        if (step < 0) throw Error("run '" + dir + "' has no prepared state before a cyclic shear (--at start)");
        when.emplace_back("before shear", step);
        continue;
      }
      char* end = nullptr;
      const long k = std::strtol(a.c_str(), &end, 10);
      if (a.empty() || *end != '\0' || k < 1)
        throw Error("--at '" + a + "': give start or a reversal number 1, 2, ... (the end of half cycle k)");
      if (k > static_cast<long>(reversals.size()))
        throw Error("--at " + a + ": run '" + dir + "' has " + std::to_string(reversals.size()) + " reversals");
      const SeriesRow& rev = reversals[static_cast<std::size_t>(k - 1)];
      when.emplace_back("reversal " + a + " (cycle " + std::to_string(rev.cycle) + " " + rev.phase + ")", rev.step);
    }
    // a row of contact normals, then a row of long axes, one column per moment
    std::vector<render::RoseView> axes;
    for (const auto& [what, step] : when) {
      if (!std::binary_search(steps.begin(), steps.end(), step))
        throw Error("run '" + dir + "' has no snapshot at step " + std::to_string(step) + " (" + what + ")");
      const SnapshotFabricInput in = read_snapshot_fabric_input(dir + "/snapshots/" + std::to_string(step));
      auto views = rose_views(rose_of(in.contacts, in.grains));
      for (auto& v : views) v.title = (run_dirs.size() > 1 ? name + ", " : std::string()) + what + ": " + v.title;
      roses.push_back(views[0]);
      axes.push_back(views[1]);
    }
    if (per_run && per_run != when.size())
      throw Error("--kind rose: every run needs the same moments (--at), '" + dir + "' has " + std::to_string(when.size()));
    per_run = when.size();
    roses.insert(roses.end(), axes.begin(), axes.end());
  }
  const std::string title = (run_dirs.size() == 1 ? (labels.empty() ? scene_title(load_scene(run_dirs[0] + "/scene.toml")) : labels[0]) + ": rose diagrams"
                                                  : std::string("Rose diagrams")) +
                            " (each with a mean of 1: the grey circle is isotropic; dashed: the fit)";
  draw_roses(roses, static_cast<int>(per_run), title, width, height, out);
  return 0;
}

int fabric_figure(const std::vector<std::string>& run_dirs, const std::vector<std::string>& labels, const std::string& out,
                  int width, int height) {
  render::ChartPanel loops, relation;
  loops.title = "q/p and the fabric's (a_c + a_n + a_t + a_l)_yy / 2";
  loops.x_label = "axial strain ε_1 (%)";
  loops.y_label = "stress ratio q/p";
  relation.title = "stress-force-fabric relation over the shear";
  relation.x_label = "q/p";
  relation.y_label = "(a_c + a_n + a_t + a_l)_yy / 2";
  for (std::size_t r = 0; r < run_dirs.size(); ++r) {
    const std::string& dir = run_dirs[r];
    const RunFiles run = read_run_files(dir);
    const int shear = first_shear_stage(run.scene);
    render::ChartLine qp, fab, rel;
    qp.label = r < labels.size() ? labels[r] : scene_title(run.scene);
    qp.colour = rel.colour = static_cast<int>(2 * r);
    fab.colour = static_cast<int>(2 * r + 1);
    fab.label = qp.label + ": fabric";
    qp.label += ": q/p";
    for (const auto& row : run.series) {
      if (row.stage != shear) continue;
      const double f = shear_measure_qp_fabric(row);
      qp.x.push_back(100 * row.eps_1), qp.y.push_back(row.q_over_p);
      fab.x.push_back(100 * row.eps_1), fab.y.push_back(f);
      rel.x.push_back(row.q_over_p), rel.y.push_back(f);
    }
    if (qp.x.empty()) throw Error("run '" + dir + "' has no cyclic-shear rows yet: nothing to plot");
    rel.label = fab.label.substr(0, fab.label.size() - 8);
    loops.lines.push_back(qp);
    loops.lines.push_back(fab);
    relation.lines.push_back(rel);
  }
  render::ChartLine one;
  one.label = "equality";
  one.dashed = true;
  one.colour = 5;
  one.x = {-1, 1};
  one.y = {-1, 1};
  relation.lines.push_back(one);
  draw_chart({loops, relation}, 2, width, height, out);
  return 0;
}

int figure(const std::vector<std::string>& run_dirs, const std::vector<std::string>& labels, const std::string& out,
           const std::string& kind, int width, int height, int stage) {
  if (kind == "fabric") return fabric_figure(run_dirs, labels, out, width, height);
  if (kind == "stage") {
    // one run's stage, drawn as its kind asks (the compression's p, e and Z, the stress path...)
    if (run_dirs.size() != 1) throw Error("--kind stage draws one run's stage: give one run directory");
    const RunFiles run = read_run_files(run_dirs[0]);
    const Scene& scene = run.scene;
    const int n = static_cast<int>(scene.stages.size());
    if (stage == 0) stage = first_test_stage(scene) + 1;
    if (stage < 1 || stage > n)
      throw Error("--stage " + std::to_string(stage) + ": run '" + run_dirs[0] + "' has stages 1 .. " + std::to_string(n));
    const auto files = draw_stage_figures(scene, run.series, out, stage - 1, width, height);
    if (files.empty()) throw Error("run '" + run_dirs[0] + "' has no rows of stage " + std::to_string(stage) + " yet: nothing to plot");
    for (const auto& f : files) std::printf("figure: %s\n", f.c_str());
    return 0;
  }
  std::vector<std::string> names;
  std::vector<std::vector<render::SeriesPoint>> series;
  for (std::size_t k = 0; k < run_dirs.size(); ++k) {
    const RunFiles run = read_run_files(run_dirs[k]);
    names.push_back(k < labels.size() ? labels[k] : scene_title(run.scene));
    series.push_back(shear_points(run));
    if (series.back().empty())
      throw Error("run '" + run_dirs[k] + "' has no cyclic-shear rows in series.csv yet: nothing to plot");
    if (!run.complete) std::printf("note: %s is incomplete: %s (drawn as far as it goes)\n", run_dirs[k].c_str(), run.incomplete.c_str());
  }
  for (const auto& f : draw_figures(names, series, kind, out, width, height)) std::printf("figure: %s\n", f.c_str());
  return 0;
}

}  // namespace ovallab::cli
