// The command line of ovallab-gui, read through CLI11 as the CLI's is: every number parsed
// whole (64 bits for counts) and range-checked, every refusal naming the option and the fix,
// before any window opens.
#pragma once

#include <cstdint>
#include <string>

namespace ovallab::gui {

struct Options {
  std::string scene;       // a scene file (optional with --open or --replay)
  std::string open_dir;    // a run directory to go on from, in memory
  std::string replay_dir;  // a run directory to look through, read-only
  std::string tile;        // "K" or "KXxKY" (checked by tile_counts)
  std::string screenshot;  // PATH, taken once the requested step is reached
  std::int64_t after_steps = -1;  // step this many steps, then pause (-1: play freely)
  bool quit = false;
  bool paused = false;     // open paused instead of playing
  std::int64_t width = 1600, height = 900;
  double refresh_hz = 10;  // window redraws while the engine runs and the user is idle
  // the largest share of the wall time the idle redraws may take (software GL draws with every
  // core, so it is taken from the engine); a GPU's frames are cheap, so 1 there costs nothing
  double window_share = 0.04;
  // the history: keyframes every history_every steps within history_mb (0: none)
  std::int64_t history_mb = 1024, history_every = 1000;
  std::string record;      // FILE.mp4: record the window from the start
  std::int64_t record_every = 500;  // steps between recorded frames
  std::int64_t record_fps = 30;

  bool automated() const { return !screenshot.empty() || quit; }
};

// Parses argv into `out`. Returns -1 to go on, or the exit code: 0 after --help, 2 for a
// refusal (printed to stderr, naming the option).
int parse_options(int argc, char** argv, Options& out);

// "WxH" as two whole numbers (refuses anything else, naming `option`); for tests too
bool parse_size(const std::string& text, std::int64_t& w, std::int64_t& h);

}  // namespace ovallab::gui
