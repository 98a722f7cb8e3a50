// The ovallab subcommands; each returns the process exit code.
#pragma once

#include <string>
#include <vector>

#include "frames.h"

namespace ovallab::cli {

struct RunOptions {
  std::string scene_path;  // empty with resume
  std::string out_dir;
  bool resume = false;
  int threads = 0;          // 0: the scene's
  bool frames = true;       // render frames when the scene asks for them
  bool figures = true;
  bool quiet = false;
  long long stop_after = -1;  // stop (with a checkpoint) after this many steps, for tests
  int stages = -1;            // stop (with a checkpoint) when this many stages are done
  bool movie = false;         // run ffmpeg on the frames at the end
  std::vector<std::string> set;  // KEY=VALUE overrides of the scene (a new run only)
};

int run(const RunOptions& o);

struct TradeOptions {
  std::string scene_path, out_dir;
  std::vector<std::string> vary;  // KEY=V1,V2,...
  std::vector<std::string> variant;  // KEY=V;KEY=V;...: several keys set together, one run
  int seeds = 0;                  // other seeds for the sample-to-sample scatter
  int threads = 0;                // 0: the scene's
  bool quiet = false;
};
int trade(const TradeOptions& o);
// trade.png again from DIR/trade.csv
int trade_plot(const std::string& dir);

// mode: "local" (snakemake here), "slurm" (snakemake --slurm) or "none" (write the files only)
int sweep(const std::string& sweep_path, const std::string& out, const std::string& mode);
int sweep_point(const std::string& dir, const std::string& id);
int summarize(const std::string& dir);
int info(const std::string& scene_path);
// the cyclic shear of run B against run A, curve against curve (see compare.h)
int compare(const std::string& run_a, const std::string& run_b);
struct BenchOptions {
  std::string scene_path;
  std::vector<std::string> set;  // KEY=VALUE overrides of the scene
  int steps = 2000, repeats = 5;
  std::vector<std::string> tiles;  // "K" (K x K) or "KXxKY" copies of the sheared state (empty: the scene itself)
  std::vector<int> threads{1, 2};
  std::vector<std::string> orders{"as-is"};  // grain orders to time: as-is, hilbert, shuffled
  std::vector<std::string> lanes;            // lane widths to time (empty: the default)
  std::string cache_dir;         // keeps the prepared state between runs
  std::string snapshot_dir;      // times one snapshot of each size in every file form here
  std::string frame_dir;         // renders a frame of each size here, timed
  int frame_width = 3840, frame_height = 2160;
  bool frame_strong_only = false;  // the frame's chains: the strong network only
};
int bench(const BenchOptions& o);
int render_snapshots(const std::string& run_dir, const FrameSettings& settings, bool movie);
int figure(const std::vector<std::string>& run_dirs, const std::vector<std::string>& labels,
           const std::string& out, const std::string& kind, int width, int height, int stage = 0);
// rose diagrams of runs' snapshots: one row per run, the moments `at` ("start", reversal
// numbers; empty: the start and every reversal), two roses each (normals, long axes)
int rose_figure(const std::vector<std::string>& run_dirs, const std::vector<std::string>& labels,
                const std::vector<std::string>& at, const std::string& out, int width, int height);

}  // namespace ovallab::cli
