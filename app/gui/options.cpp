#include "options.h"

#include <CLI/CLI.hpp>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "ovallab/files/output.h"
#include "ovallab/protocol/run.h"

namespace ovallab::gui {

namespace {

// the window's sides: the smallest that still shows the panels, the largest an 8K screen has
constexpr std::int64_t kMinWidth = 320, kMaxWidth = 7680, kMinHeight = 240, kMaxHeight = 4320;

// every character a digit of one 64-bit whole number: "1e3", "0x10", " 5", "4294967297x" are no count
bool whole(std::string_view t, std::int64_t& v) {
  const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
  return !t.empty() && r.ec == std::errc() && r.ptr == t.data() + t.size();
}

bool real(const std::string& t, double& v) {
  if (t.empty()) return false;
  char* end = nullptr;
  v = std::strtod(t.c_str(), &end);
  return end == t.c_str() + t.size() && std::isfinite(v);
}

// a whole number in [lo, hi], or the text that says what to give
CLI::Validator count(std::int64_t lo, std::int64_t hi, std::string what) {
  return CLI::Validator(
      [=](std::string& s) {
        std::int64_t v = 0;
        if (whole(s, v) && v >= lo && v <= hi) return std::string();
        return "'" + s + "' is not " + what + " (a whole number " + std::to_string(lo) + " .. " + std::to_string(hi) + ")";
      },
      "N");
}

// a finite real in (lo, hi] (open below when lo_open)
CLI::Validator number(double lo, bool lo_open, double hi, std::string what) {
  return CLI::Validator(
      [=](std::string& s) {
        double v = 0;
        if (real(s, v) && (lo_open ? v > lo : v >= lo) && v <= hi) return std::string();
        char range[96];
        std::snprintf(range, sizeof range, "%s%g .. %g", lo_open ? "above " : "", lo, hi);
        return "'" + s + "' is not " + what + " (a number " + range + ")";
      },
      "X");
}

}  // namespace

bool parse_size(const std::string& text, std::int64_t& w, std::int64_t& h) {
  const auto x = text.find('x');
  return x != std::string::npos && whole(std::string_view(text).substr(0, x), w) &&
         whole(std::string_view(text).substr(x + 1), h);
}

int parse_options(int argc, char** argv, Options& o) {
  CLI::App app{"ovallab-gui: the lab's window. The engine steps in a worker thread; the window draws the grains, "
               "force chains and live plots, keeps a history to scrub back through, replays finished runs, "
               "branches new runs from any moment and records itself (docs/gui.md)"};
  app.add_option("scene", o.scene, "scene file (TOML); without one, pick from assets/scenes");
  auto* open = app.add_option("--open", o.open_dir, "a run directory to go on from (in memory: nothing is written there)");
  auto* replay = app.add_option("--replay", o.replay_dir,
                                "a run directory to look through read-only: its series with a cursor, its snapshots on a "
                                "timeline, exact states re-stepped on request (nothing is written there)");
  auto* tile = app.add_option("--tile", o.tile, "K or KXxKY: replace the state by that many copies of it (a large sample)")
                   ->check(CLI::Validator(
                       [](std::string& s) {
                         try {
                           tile_counts(s);
                           return std::string();
                         } catch (const std::exception& e) {
                           return std::string(e.what());
                         }
                       },
                       "K|KXxKY"));
  replay->excludes(open)->excludes(tile);
  app.add_option("--screenshot", o.screenshot, "PATH: a PNG of the window once --after-steps are done");
  app.add_option("--after-steps", o.after_steps, "step N steps, then pause (with --quit: then close)")
      ->check(count(0, 1000000000000000, "a step count"));
  app.add_flag("--quit", o.quit, "close once --after-steps are done (and the screenshot taken)");
  app.add_flag("--paused", o.paused, "open paused (default: playing)");
  std::string size;
  app.add_option("--size", size, "WxH: the window's size in pixels (default 1600x900)")
      ->check(CLI::Validator(
          [](std::string& s) {
            std::int64_t w = 0, h = 0;
            if (parse_size(s, w, h) && w >= kMinWidth && w <= kMaxWidth && h >= kMinHeight && h <= kMaxHeight) return std::string();
            return "'" + s + "' is no window size: give WxH with W " + std::to_string(kMinWidth) + " .. " +
                   std::to_string(kMaxWidth) + " and H " + std::to_string(kMinHeight) + " .. " + std::to_string(kMaxHeight) +
                   " pixels (e.g. --size 1600x900)";
          },
          "WxH"));
  app.add_option("--refresh", o.refresh_hz, "HZ: redraws per second while the engine runs and nobody touches the window")
      ->check(number(0, true, 1000, "a redraw rate in Hz (e.g. 0.1 for one in 10 s)"));
  app.add_option("--window-share", o.window_share, "S: the largest share of the wall time idle redraws may take")
      ->check(number(0, true, 1, "a share of the wall time"));
  app.add_option("--history-mb", o.history_mb, "MB: the memory the history of recent states may take (0: no history)")
      ->check(count(0, 1 << 20, "a memory budget in MB"));
  app.add_option("--history-every", o.history_every, "N: steps between the history's exact states (keyframes)")
      ->check(count(1, 1000000000, "a step count"));
  app.add_option("--record", o.record, "FILE.mp4: record the window through ffmpeg from the start (a new file)")
      ->check(CLI::Validator(
          [](std::string& s) {
            if (s.size() > 4 && s.compare(s.size() - 4, 4, ".mp4") == 0) return std::string();
            return "'" + s + "' is no movie name: give a file name ending in .mp4";
          },
          "FILE.mp4"));
  app.add_option("--record-every", o.record_every, "N: engine steps between recorded frames (default 500)")
      ->check(count(1, 1000000000, "a step count"));
  app.add_option("--record-fps", o.record_fps, "F: the movie's frames per second (default 30)")
      ->check(count(1, 240, "a frame rate"));
  app.set_version_flag("--version", std::string("ovallab-gui ") + ovallab_version() + " (commit " + ovallab_commit() + ")",
                       "the version and the commit it was built from");
  app.footer("See also ovallab(1), the command line: runs, resumes, frames, figures, sweeps.");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    std::fputs(app.help().c_str(), stdout);
    return 0;
  } catch (const CLI::CallForVersion& e) {
    std::printf("%s\n", e.what());
    return 0;
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "ovallab-gui: %s\n  (ovallab-gui --help lists the options)\n", e.what());
    return 2;
  }
  if (!size.empty()) parse_size(size, o.width, o.height);
  // what the options need of each other, named
  const auto refuse = [](const char* why) {
    std::fprintf(stderr, "ovallab-gui: %s\n", why);
    return 2;
  };
  if (!o.tile.empty() && o.scene.empty() && o.open_dir.empty()) return refuse("--tile needs a scene or --open RUN_DIR to copy");
  if (o.automated() && o.scene.empty() && o.open_dir.empty() && o.replay_dir.empty())
    return refuse("--screenshot and --quit need a scene, --open RUN_DIR or --replay RUN_DIR");
  if (!o.replay_dir.empty() && !o.scene.empty())
    return refuse("--replay takes its scene from the run directory: give no scene file with it");
  if (!o.screenshot.empty() && o.after_steps < 0 && o.replay_dir.empty()) o.after_steps = 0;
  return -1;
}

}  // namespace ovallab::gui
