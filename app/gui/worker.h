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

#include "ovallab/protocol/run.h"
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
    // the timeline (worker_timeline.cpp): count = the step; value 1 = the exact state there
    // (re-stepped from the keyframe before it), 0 = the nearest keyframe or snapshot at once
    // (while the cursor is dragged)
    Seek,
    Fork,               // path = a new run directory from the state under the cursor
    SetHistory,         // value = budget (MB), count = steps between keyframes
    RecordEvery,        // count = steps between recorded frames, 0 = not recording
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

// Where the state shown lies on the timeline, and what the history holds.
struct TimelineNumbers {
  bool replay = false;              // a run directory looked through read-only
  std::string replay_dir;
  std::int64_t first = 0, last = 0; // the timeline's ends (steps)
  std::int64_t cursor = 0;          // the step shown
  bool at_head = true;              // live: the newest state (Play goes on from here)
  bool exact = true;                // the engine's state (replay: else a snapshot's files)
  long long snapshot = -1;          // replay: the snapshot drawn
  std::vector<std::int64_t> keyframes;     // the history's exact states
  std::vector<long long> snapshots;        // replay: the run's snapshots
  std::int64_t checkpoint_step = -1;       // replay: the run's checkpoint (-1: none)
  std::size_t history_bytes = 0;
  double history_budget_mb = 0;
  std::int64_t history_every = 0;
  std::int64_t seeking_to = -1;     // re-stepping toward this step
  double last_seek_ms = 0;          // the last exact seek: its time and steps re-stepped
  std::int64_t last_seek_steps = 0;
  std::string exact_note;           // replay: why the exact state is not offered here ("" when it is)
  std::int64_t record_every = 0;    // steps between recorded frames, 0 = not recording
};

struct Snapshot {
  std::uint64_t serial = 0;         // increases with every publish
  std::shared_ptr<const render::Frame> frame;
  PanelNumbers panel;
  TimelineNumbers timeline;
  // a frame due to the movie being recorded (every RecordEvery steps): the worker steps on
  // only once the window has taken it, so no frame of the fixed step is lost
  bool record_frame = false;
  std::vector<std::string> messages;  // the last messages (events, refusals, errors)
  std::uint64_t message_count = 0;    // messages ever posted
};

class Replay;

// What a worker starts from, made (or refused, with the cause) before any window opens.
struct Start {
  std::string scene_path;     // what Reload reads again
  Scene loaded;               // what Restart goes back to
  std::unique_ptr<Run> run;
  std::string origin;         // named in a branch's manifest: the scene file or run directory
  std::shared_ptr<Replay> replay;
  static Start scene(const std::string& path);      // load_scene; throws ovallab::Error
  // go on from a run directory in memory (with no scene before it, its own scene is the one
  // Restart goes back to); throws ovallab::Error
  void open(const std::string& dir);
  void tile(const std::string& counts);             // Run::tile; throws ovallab::Error
  static Start replay_of(const std::string& dir);   // read-only; throws ovallab::Error
};

struct WorkerSettings {
  bool play = false;
  double history_mb = 1024;          // the history's budget (0: none)
  std::int64_t history_every = 1000; // steps between its keyframes
};

class Worker {
 public:
  static constexpr double publish_hz = 30.0;

  // Loads the scene and builds the engine (throws ovallab::Error); the thread starts paused
  // unless `play`.
  explicit Worker(const std::string& scene_path, bool play = false);
  Worker(Start start, const WorkerSettings& settings);
  ~Worker();  // stops and joins
  Worker(const Worker&) = delete;
  Worker& operator=(const Worker&) = delete;

  void send(Command c);
  // the latest published snapshot (never null); a short lock, then the caller owns a reference.
  // Taking it lets the worker publish the next (see taken_): call it when about to draw.
  std::shared_ptr<const Snapshot> latest() const;
  // applies the queued commands, publishes once more and joins; idempotent
  void stop();

  // a frame for the movie is published and not taken yet (the window draws it at once)
  bool record_frame_waiting() const { return record_pending_.load(std::memory_order_relaxed); }

  // engine steps taken since construction or the last restart, including ones not yet published
  std::int64_t steps_done() const { return steps_done_.load(std::memory_order_relaxed); }

 private:
  struct Engine;  // scene, simulation, protocol, series: touched by the worker thread only

  void loop();
  void apply(const Command& c);
  void publish(bool record_frame = false);
  void post(std::string message);
  void restart_engine(const Scene& scene);
  void new_run();  // a run replaced (restart, open, tile): its history starts again
  void set_stage_key(const std::string& key, double value);
  // one step of the run under way: posts its events, keeps its keyframes
  void step_live();
  // the timeline (worker_timeline.cpp)
  void seek(std::int64_t step, bool exact);
  void step_toward_seek();       // one step of a seek under way
  void branch_here();            // the run goes on from the cursor: the states after it go
  void fork(const std::string& dir);
  bool refuse_in_replay(const char* what);  // posts the refusal of an edit in a replay
  void make_exact_run(std::int64_t target); // replay: an engine at or before target
  void fill_timeline(TimelineNumbers& t) const;
  void finish_seek();
  // replay: why the exact state at `step` is not offered ("" when it is)
  std::string exact_note(std::int64_t step) const;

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
  mutable std::atomic<bool> record_pending_{false};

  std::atomic<std::int64_t> steps_done_{0};
};

}  // namespace ovallab::gui
