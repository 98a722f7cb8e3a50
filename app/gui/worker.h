// The engine thread of ovallab-gui and its exchange with the window, independent of ImGui.
//
// The worker thread alone owns the Scene, the Simulation and the Protocol (MuJoCo simulate's
// pattern). It publishes finished snapshots (a render::Frame plus the panel numbers) by swapping
// a shared_ptr under a short lock; the window takes the latest and draws it with no lock held.
// Edits from the window are Commands queued here and applied by the worker between steps. The
// worker never waits for the window: publishing is a pointer swap, at most ~30 times a second.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "ovallab/protocol/protocol.h"
#include "ovallab/render/frame.h"

namespace ovallab::gui {

struct Command {
  enum class Kind {
    Play,
    Pause,
    Step,               // count steps, then pause
    Speed,              // count steps per publish tick; 0 = as fast as possible
    Restart,            // the scene as loaded, from step 0
    Reload,             // read the scene file again, then restart; path = a preset, or empty
    SaveCheckpoint,     // path = run directory (checkpoint.bin, series.csv, manifest.json)
    OpenCheckpoint,     // path = run directory written by SaveCheckpoint or `ovallab run`
    Tile,               // path = "K" or "KXxKY": that many copies of the state (Run::tile)
    // a live key of the stage kind under way (or the next test stage's): path = the key (one of
    // the kind's live_keys, safe: they only steer the boundary control), value = its value
    SetStageKey,
    // edits that are not safe live: refused with a message, or checked against the critical step
    SetGrainCount,
    SetStiffness,
    SetTimeStep,        // value = dt (s); accepted only below the critical step
  };
  Kind kind = Kind::Pause;
  double value = 0;
  std::int64_t count = 0;
  std::string path;
};

// The numbers of the panels, measured by the worker when it publishes.
struct PanelNumbers {
  std::string scene_name, scene_path;
  std::string stage, phase;
  int stage_index = 0, n_stages = 0;
  int cycle = 0, cycles = 0;   // Protocol::cycle_number(); cycles of the current (or next) cyclic stage
  bool cyclic = false;         // the stage under way counts cycles
  SeriesRow row;               // step, strains, p, q/p, e, Z, contacts, sliding, inertial number
  std::int64_t n_particles = 0;
  int threads = 1;
  // the engine's thread pool so far: loops split over the threads, and threads that ran a part
  std::uint64_t split_loops = 0;
  int threads_used = 0;
  double particle_steps_per_s = 0;  // while running, over the last publish interval
  double mean_particle_steps_per_s = 0;  // over all stepping time since the (re)start
  std::int64_t steps_done = 0;      // steps taken since the (re)start
  double dt_s = 0, dt_critical_s = 0;
  // live keys of the stage kind under way (or the next test stage's) as the worker holds them
  // (the UI shows these, not its own guesses)
  struct LiveKey {
    std::string key, doc, unit;
    double value = 0;
  };
  std::string live_kind;  // the kind's type name, "" when no stage has live keys
  std::vector<LiveKey> live;
  double live_value(const std::string& key) const;  // NaN if the kind has no such live key
  std::int64_t speed = 0;           // steps per tick, 0 = as fast as possible
  bool running = false, done = false;
  std::int64_t steps_left = -1;     // of a Step command, -1 when playing freely
  std::string error;                // the engine's last error (it pauses on one)
};

struct Snapshot {
  std::uint64_t serial = 0;         // increases with every publish
  std::shared_ptr<const render::Frame> frame;
  PanelNumbers panel;
  std::vector<std::string> messages;  // the last messages (events, refusals, errors)
  std::uint64_t message_count = 0;    // messages ever posted
};

class Worker {
 public:
  static constexpr double publish_hz = 30.0;

  // Loads the scene and builds the engine (throws ovallab::Error); the thread starts paused
  // unless `play`.
  explicit Worker(const std::string& scene_path, bool play = false);
  ~Worker();  // stops and joins
  Worker(const Worker&) = delete;
  Worker& operator=(const Worker&) = delete;

  void send(Command c);
  // the latest published snapshot (never null); a short lock, then the caller owns a reference.
  // Taking it lets the worker publish the next (see taken_): call it when about to draw.
  std::shared_ptr<const Snapshot> latest() const;
  // applies the queued commands, publishes once more and joins; idempotent
  void stop();

  // engine steps taken since construction or the last restart, including ones not yet published
  std::int64_t steps_done() const { return steps_done_.load(std::memory_order_relaxed); }

 private:
  struct Engine;  // scene, simulation, protocol, series: touched by the worker thread only

  void loop();
  void apply(const Command& c);
  void publish();
  void post(std::string message);
  void restart_engine(const Scene& scene);
  void set_stage_key(const std::string& key, double value);

  std::unique_ptr<Engine> engine_;
  std::thread thread_;

  // the command queue (window -> worker)
  mutable std::mutex queue_mutex_;
  std::condition_variable queue_cv_;
  std::deque<Command> queue_;
  bool quit_ = false;
  std::atomic<bool> pending_{false};  // checked every step, so the queue lock is not

  // the published snapshot (worker -> window)
  mutable std::mutex snapshot_mutex_;
  std::shared_ptr<const Snapshot> snapshot_;
  // a reader has taken the latest snapshot: while running, the next is built only then, so a
  // window that redraws twice a second costs the engine two frame builds a second, not 30
  // (at 1e5 grains a build, with its roses, takes tens of ms of the engine's thread)
  mutable std::atomic<bool> taken_{true};

  std::atomic<std::int64_t> steps_done_{0};
};

}  // namespace ovallab::gui
