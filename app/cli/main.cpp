// ovallab: the headless command line. run a scene, resume it, inspect it, benchmark it,
// re-render its snapshots and draw the paper's figures.
#include <CLI/CLI.hpp>
#include <cstdio>

#include "commands.h"
#include "frames.h"
#include "ovallab/engine/error.h"
#include "ovallab/engine/simulation.h"
#include "ovallab/files/output.h"
#include "ovallab/protocol/schema.h"
#include "ovallab/files/sweep_file.h"

namespace {
std::string command(const CLI::App& app) {
  for (const auto* s : app.get_subcommands()) return s->get_name();
  return "";
}
}  // namespace

int main(int argc, char** argv) {
  ovallab::set_invocation(argc, argv);
  CLI::App app{"ovallab: an interactive visual lab for DEM of ovals in a periodic cell"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("ovallab ") + ovallab::ovallab_version() + " (commit " +
                                        ovallab::ovallab_commit() + ", " + ovallab::ovallab_build_type() + " build, " +
                                        (ovallab::cli::FrameRecorder::available() ? "renderer OSMesa" : "no renderer") + ")");

  ovallab::cli::RunOptions run;
  auto* r = app.add_subcommand("run", "run a scene's protocol headless: series, snapshots, checkpoints, frames, figures");
  r->add_option("scene", run.scene_path, "scene file (TOML), e.g. assets/scenes/quick.toml");
  r->add_option("--out", run.out_dir, "output directory");
  r->add_option("--resume", run.out_dir, "continue the run in this directory from its last checkpoint");
  r->add_option("--threads", run.threads, "engine threads (default: the scene's)");
  r->add_flag("--no-frames{false}", run.frames, "do not render PNG frames");
  r->add_flag("--no-figures{false}", run.figures, "do not draw the report figures");
  r->add_flag("--quiet", run.quiet, "no progress output");
  r->add_option("--stop-after", run.stop_after, "stop after this many steps with a checkpoint (tests)");
  r->add_flag("--movie", run.movie, "turn the frames into movie.mp4 with ffmpeg at the end (if installed)");
  r->add_option("--stages", run.stages, "stop with a checkpoint when this many stages are done (prepare once, shear later)");
  r->add_option("--set", run.set, "KEY=VALUE: change a scene key for this run, as table.key or stage.N.key "
                                  "(e.g. --set material.kn_N_m=5e7 --set stage.2.cycles=1); the run's scene.toml records it. With "
                                  "--resume: threads, name, [output] and the keys of a stage not begun yet, recorded in the "
                                  "manifest (docs/running.md)");
  // the lanes of the engine's passes: every choice gives the same bits (docs/engine.md)
  std::string lanes;
  const auto lane_names = [] {
    std::vector<std::string> l = ovallab::lane_targets();
    l.insert(l.begin(), "best");
    return l;
  }();
  const std::string lanes_doc = "the engine's lanes: best (default), or one of " + [&] {
    std::string s;
    for (std::size_t k = 1; k < lane_names.size(); ++k) s += (k > 1 ? ", " : "") + lane_names[k];
    return s;
  }() + " (the same bits on every one; OVALLAB_LANES sets the default)";
  r->add_option("--lanes", lanes, lanes_doc)->check(CLI::IsMember(lane_names));
  std::string run_preset;
  r->add_option("--preset", run_preset, "fast, balanced or paper: measured settings over the scene's own (docs/trade.md)")
      ->check(CLI::IsMember({"none", "paper", "balanced", "fast"}))
      ->each([&](const std::string& v) { run.set.insert(run.set.begin(), "preset=\"" + v + "\""); });

  ovallab::cli::TradeOptions trade;
  auto* t = app.add_subcommand("trade", "the speed/accuracy trade: each setting's cost and error against the scene, "
                                        "its noise floor and the seed scatter");
  t->add_option("scene", trade.scene_path, "scene file")->required();
  t->add_option("--vary", trade.vary, "KEY=V1,V2,... a scene key and the values to try, one at a time (repeatable), "
                                      "e.g. time.dt_fraction=0.1,0.2 or stage.2.strain_increment=4e-7,1e-6");
  t->add_option("--variant", trade.variant, "[NAME:] KEY=V;KEY=V;... several keys set together as one variant, named NAME (repeatable), "
                                         "e.g. 'sample.aspect_ratio=1.0;material.contact_law=\"rolling\"'");
  t->add_option("--out", trade.out_dir, "output directory (trade.csv, trade.md, trade.png, runs/, prepared/)")->required();
  t->add_option("--seeds", trade.seeds, "other seeds run for the sample-to-sample scatter")->check(CLI::Range(0, 100));
  t->add_option("--threads", trade.threads, "engine threads (default: the scene's)")->check(CLI::Range(0, 256));
  t->add_flag("--quiet", trade.quiet, "no progress output");
  std::string trade_plot_dir;
  auto* tp = app.add_subcommand("trade-plot", "draw trade.png again from a trade directory's trade.csv");
  tp->add_option("dir", trade_plot_dir, "a directory written by ovallab trade")->required();

  std::string sweep_file, sweep_out, sweep_mode = "local", point_dir, point_id, summary_dir;
  auto* sw = app.add_subcommand("sweep", "a grid of scene keys as one run per point, a Snakemake workflow that runs them "
                                         "(here or on Slurm) and summary.csv");
  sw->add_option("sweep", sweep_file, "the sweep file (TOML): scene = \"base.toml\" and a [grid] of keys")->required();
  sw->add_option("--out", sweep_out, "the sweep directory")->required();
  sw->add_option("--run", sweep_mode, "local (snakemake here), slurm (snakemake --slurm) or none (the files only)")
      ->check(CLI::IsMember({"local", "slurm", "none"}));
  auto* sp = app.add_subcommand("sweep-point", "run or resume one point of a sweep (the workflow's step)");
  sp->add_option("dir", point_dir, "the sweep directory")->required();
  sp->add_option("id", point_id, "the point (p000, ...)")->required();
  auto* su = app.add_subcommand("summarize", "summary.csv, failures.csv and figures/ of a sweep's points");
  su->add_option("dir", summary_dir, "the sweep directory")->required();

  std::string cmp_a, cmp_b;
  auto* cm = app.add_subcommand("compare", "run B's cyclic shear against run A's: q/p, Z and eps_v against eps_1, per half cycle");
  cm->add_option("run_a", cmp_a, "the reference run directory")->required();
  cm->add_option("run_b", cmp_b, "the run directory compared with it")->required();

  std::string info_scene;
  auto* i = app.add_subcommand("info", "a scene: the resolved scene, critical step, what it models, estimated cost; "
                                       "a run directory: its last state and the fabric of its last snapshot");
  i->add_option("scene", info_scene, "scene file, or run directory")->required();

  auto* k = app.add_subcommand("keys", "every scene key with its unit, default, range and meaning (Markdown)");
  bool sweep_keys = false;
  k->add_flag("--sweep", sweep_keys, "the keys of a sweep file instead");

  ovallab::cli::BenchOptions bench;
  auto* b = app.add_subcommand("bench", "particle-steps per second on the scene's sheared state (and K x K copies of it)");
  b->add_option("scene", bench.scene_path, "scene file")->required();
  b->add_option("--steps", bench.steps, "steps per timed run")->check(CLI::Range(1, 100000000));
  b->add_option("--repeats", bench.repeats, "timed runs (the median is reported)")->check(CLI::Range(1, 1000));
  b->add_option("--tile", bench.tiles,
                "K or KXxKY: also time K x K (KX x KY) copies of the sheared state (repeatable: --tile 2 --tile 42x12)");
  b->add_option("--threads", bench.threads, "thread counts to time (default 1 and 2)")->check(CLI::Range(1, 256));
  b->add_option("--set", bench.set, "KEY=VALUE: change a scene key, as ovallab run --set");
  b->add_option("--order", bench.orders, "grain orders to time (repeatable): as-is (the tiles' own), hilbert (along a "
                                         "Hilbert curve), shuffled (random: what a sort would save at worst)")
      ->check(CLI::IsMember({"as-is", "hilbert", "shuffled"}));
  b->add_option("--snapshots", bench.snapshot_dir,
                "DIR: also write one snapshot of each size as CSV, VTK XML (raw, zlib) and legacy VTK into DIR, timed");
  b->add_option("--frame", bench.frame_dir, "DIR: also render a frame of each size into DIR (the scene layout), timed");
  b->add_option("--frame-width", bench.frame_width, "pixels")->check(CLI::Range(16, 16384));
  b->add_option("--frame-height", bench.frame_height, "pixels")->check(CLI::Range(16, 16384));
  b->add_flag("--frame-strong", bench.frame_strong_only, "the frame's chains: the strong network only (fn > <fn>)");
  b->add_option("--cache", bench.cache_dir, "keep the prepared state in this directory and read it next time");
  b->add_option("--lanes", bench.lanes, "lane widths to time, side by side (repeatable; default: best): " + lanes_doc)
      ->check(CLI::IsMember(lane_names));

  std::string render_dir;
  ovallab::cli::FrameSettings rs;
  std::vector<double> range;
  bool render_movie = false;
  auto* re = app.add_subcommand("render", "re-render a run's snapshots to PNG with other settings");
  re->add_option("run_dir", render_dir, "a run directory")->required();
  re->add_option("--layout", rs.layout, "scene+plots or scene")->check(CLI::IsMember({"scene+plots", "scene"}));
  re->add_option("--colour", rs.colour, "force, coordination, rotation or velocity")
      ->check(CLI::IsMember({"force", "coordination", "rotation", "velocity"}));
  re->add_option("--map", rs.colour_map, "viridis, magma or cividis")->check(CLI::IsMember({"viridis", "magma", "cividis"}));
  re->add_option("--range", range,
                 "fixed colour range MIN MAX in the quantity's unit (default for force: 0 .. the largest 98th "
                 "percentile over the run's snapshots, one range for the whole movie)")
      ->expected(2);
  re->add_option("--width", rs.width)->check(CLI::Range(16, 8192));
  re->add_option("--height", rs.height)->check(CLI::Range(16, 8192));
  re->add_flag("--strong", rs.strong_only, "strong force network only (fn > mean)");
  re->add_flag("--images", rs.periodic_images, "draw periodic images around the cell");
  re->add_flag("--movie", render_movie, "turn the frames into movie.mp4 with ffmpeg (if installed)");

  std::vector<std::string> fig_dirs, fig_labels;
  std::string fig_out, fig_kind = "all";
  int fw = 1600, fh = 1200, fig_stage = 0;
  auto* f = app.add_subcommand("figure", "the paper's Figs. 2-5 overlaying several runs, or one run's stage as its kind plots it");
  f->add_option("run_dirs", fig_dirs, "run directories")->required();
  // the extension is checked in the command (figure_path_error): refused with exit 1, before anything is read
  f->add_option("--out", fig_out, "the figure's file: .png (drawn as the frames are), .pdf or .svg (vectors, text kept as "
                                  "text); the format from the extension")
      ->required();
  f->add_option("--kind", fig_kind, "all, 2 (q/p-eps1), 3 (q/p-gamma), 4 (q/p-epsv), 5 (Z-eps1), rose (rose diagrams "
                                    "of the snapshots), fabric (q/p against (a_c + a_n + a_t + a_l)_yy / 2), stage (one run's "
                                    "stage as its kind plots it: a compression's p, e, Z; the stress path, r_u ...)")
      ->check(CLI::IsMember({"all", "2", "3", "4", "5", "rose", "fabric", "stage"}));
  std::vector<std::string> fig_at;
  f->add_option("--at", fig_at, "--kind rose: the moments, start and reversal numbers (default: start and every reversal)")
      ->delimiter(',');
  f->add_option("--stage", fig_stage, "--kind stage: the stage, from 1 (default: the test, the first after the preparations)")
      ->check(CLI::Range(1, 1000));
  f->add_option("--label", fig_labels, "legend label per run (default: the scene name)");
  f->add_option("--width", fw)->check(CLI::Range(16, 8192));
  f->add_option("--height", fh)->check(CLI::Range(16, 8192));

  // a first word that is no command: name it, rather than CLI11's "a subcommand is required"
  if (argc > 1 && argv[1][0] != '-') {
    bool known = false;
    std::string names;
    for (const auto* s : app.get_subcommands([](const CLI::App*) { return true; })) {
      known = known || s->get_name() == argv[1];
      names += (names.empty() ? "" : ", ") + s->get_name();
    }
    if (!known) {
      std::fprintf(stderr, "ovallab: unknown command '%s'; the commands are %s (ovallab --help)\n", argv[1], names.c_str());
      return 2;
    }
  }
  CLI11_PARSE(app, argc, argv);
  try {
    if (!lanes.empty()) ovallab::set_default_lanes(lanes);
    if (*r) {
      run.resume = r->count("--resume") > 0;
      if (run.out_dir.empty() || (!run.resume && run.scene_path.empty())) {
        std::fprintf(stderr, "ovallab run: give SCENE --out DIR, or --resume DIR\n");
        return 2;
      }
      return ovallab::cli::run(run);
    }
    if (*i) return ovallab::cli::info(info_scene);
    if (*t) return ovallab::cli::trade(trade);
    if (*tp) return ovallab::cli::trade_plot(trade_plot_dir);
    if (*cm) return ovallab::cli::compare(cmp_a, cmp_b);
    if (*sw) return ovallab::cli::sweep(sweep_file, sweep_out, sweep_mode);
    if (*sp) return ovallab::cli::sweep_point(point_dir, point_id);
    if (*su) return ovallab::cli::summarize(summary_dir);
    if (*k) {
      std::fputs((sweep_keys ? ovallab::sweep_keys_markdown() : ovallab::schema::markdown_table()).c_str(), stdout);
      return 0;
    }
    if (*b) return ovallab::cli::bench(bench);
    if (*re) {
      if (range.size() == 2) {
        rs.fixed_range = true;
        rs.range_min = range[0];
        rs.range_max = range[1];
      }
      return ovallab::cli::render_snapshots(render_dir, rs, render_movie);
    }
    if (*f) {
      if (const std::string why = ovallab::cli::figure_path_error(fig_out); !why.empty()) throw ovallab::Error(why);
    }
    if (*f && fig_kind == "rose") return ovallab::cli::rose_figure(fig_dirs, fig_labels, fig_at, fig_out, fw, fh);
    if (*f) return ovallab::cli::figure(fig_dirs, fig_labels, fig_out, fig_kind, fw, fh, fig_stage);
  } catch (const ovallab::Error& e) {
    std::fprintf(stderr, "ovallab %s: error: %s\n", command(app).c_str(), e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ovallab %s: error: %s\n", command(app).c_str(), e.what());
    return 1;
  }
  return 0;
}
