#include "worker.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "frame_builder.h"
#include "ovallab/engine/error.h"
#include "ovallab/protocol/schema.h"
#include "worker_engine.h"

namespace ovallab::gui {

double PanelNumbers::live_value(const std::string& key) const {
  for (const auto& l : live)
    if (l.key == key) return l.value;
  return std::nan("");
}

namespace {
constexpr std::size_t max_messages = 64;

std::string fmt(const char* f, double v) {
  char buf[160];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}
std::string step_text(std::int64_t s) { return std::to_string(s); }
}  // namespace

Start Start::scene(const std::string& path) {
  Start s;
  s.scene_path = path;
  s.loaded = load_scene(path);
  s.origin = path;
  s.run = std::make_unique<Run>(s.loaded);
  return s;
}

void Start::open(const std::string& dir) {
  std::error_code ec;
  if (!std::filesystem::exists(dir, ec))
    throw Error("no such directory: give a run directory (written by ovallab run, or the window's Save checkpoint)");
  if (!std::filesystem::is_directory(dir, ec))
    throw Error("is a file, not a run directory: give the directory that holds scene.toml, series.csv and checkpoint.bin");
  Run::ResumeOptions r;
  r.write = false;  // continued in memory: nothing is written into the directory
  r.threads = run ? run->scene().threads : 0;
  std::unique_ptr<Run> opened = Run::resume(dir, r);
  if (!run) {  // no scene before it: Restart goes back to the run's own scene
    scene_path = dir + "/scene.toml";
    loaded = load_scene(scene_path);
  }
  run = std::move(opened);
  origin = dir;
}

void Start::tile(const std::string& counts) {
  const auto [kx, ky] = tile_counts(counts);
  run->tile(kx, ky);
}

Start Start::replay_of(const std::string& dir) {
  Start s;
  s.replay = std::make_shared<Replay>(dir);
  s.scene_path = dir + "/scene.toml";
  s.loaded = s.replay->files().scene;
  s.origin = dir;
  return s;
}

Worker::Worker(const std::string& scene_path, bool play) : Worker(Start::scene(scene_path), WorkerSettings{play}) {}

Worker::Worker(Start start, const WorkerSettings& settings) : engine_(std::make_unique<Engine>()) {
  Engine& e = *engine_;
  e.path = start.scene_path;
  e.loaded = std::move(start.loaded);
  e.origin = start.origin;
  e.history = History(settings.history_mb, settings.history_every);
  e.replay = start.replay;
  if (e.replay) {
    // the run's end first: the whole series on the plots, the last snapshot in the view
    e.exact = false;
    e.cursor = e.replay->last_step();
    const Replay& r = *e.replay;
    post("replaying " + r.dir() + " (read-only): " + std::to_string(r.rows().size()) + " series rows to step " +
         step_text(r.last_step()) + ", " + std::to_string(r.snapshots().size()) + " snapshots, " +
         (r.checkpoint_step() >= 0 ? "its checkpoint at step " + step_text(r.checkpoint_step())
                                   : "no checkpoint to start from (" + r.checkpoint_problem() +
                                         "): exact states are re-stepped from the scene at step 0"));
  } else {
    e.run = std::move(start.run);
    new_run();
    e.running = settings.play;
  }
  publish();
  thread_ = std::thread([this] { loop(); });
}

Worker::~Worker() { stop(); }

void Worker::new_run() {
  Engine& e = *engine_;
  e.history.clear();
  e.at_head = true;
  e.head_rows.clear();
  e.head_step = e.run->sim().step_count();
  e.seek_target = -1;
  e.error.clear();
  e.steps_left = -1;
  e.history.add(*e.run);
}

void Worker::restart_engine(const Scene& scene) {
  Engine& e = *engine_;
  e.run = std::make_unique<Run>(scene);
  new_run();
  steps_done_.store(0, std::memory_order_relaxed);
  e.rate_steps0 = 0;
  e.rate_t0 = Clock::now();
  e.stepping_seconds = 0;
}

void Worker::send(Command c) {
  {
    std::lock_guard<std::mutex> lock(queue_mutex_);
    queue_.push_back(std::move(c));
    pending_.store(true, std::memory_order_release);
  }
  queue_cv_.notify_one();
}

std::shared_ptr<const Snapshot> Worker::latest() const {
  std::lock_guard<std::mutex> lock(snapshot_mutex_);
  taken_.store(true, std::memory_order_relaxed);
  record_pending_.store(false, std::memory_order_relaxed);
  return snapshot_;
}

void Worker::stop() {
  {
    std::lock_guard<std::mutex> lock(queue_mutex_);
    quit_ = true;
    pending_.store(true, std::memory_order_release);
  }
  queue_cv_.notify_one();
  if (thread_.joinable()) thread_.join();
}

void Worker::post(std::string message) {
  Engine& e = *engine_;
  e.messages.push_back(std::move(message));
  ++e.message_count;
  while (e.messages.size() > max_messages) e.messages.pop_front();
}

void Worker::step_live() {
  Engine& e = *engine_;
  e.run->step();
  bool restarted = false;
  for (const auto& ev : e.run->events()) {
    post(ev.text);
    restarted = restarted || ev.kind == ProtocolEvent::Kind::Restart;
  }
  const std::int64_t step = e.run->sim().step_count();
  // a preparation trial went back to an earlier step: the keyframes after it were another trial's
  if (restarted) e.history.add(*e.run);
  else if (e.history.due(step)) {
    if (e.replay) e.history.insert(*e.run);
    else e.history.add(*e.run);
  }
  if (e.replay) e.cursor = step;
  else e.head_step = step;
}

void Worker::loop() {
  Engine& e = *engine_;
  const auto tick = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / publish_hz));
  auto next_publish = Clock::now() + tick;
  std::int64_t steps_this_tick = 0;
  bool dirty = false;  // something changed since the last publish
  auto last = Clock::now();
  for (;;) {
    if (pending_.load(std::memory_order_acquire)) {
      std::deque<Command> todo;
      bool quit;
      {
        std::lock_guard<std::mutex> lock(queue_mutex_);
        todo.swap(queue_);
        quit = quit_;
        pending_.store(false, std::memory_order_relaxed);
      }
      // a dragged cursor sends a seek a frame: only the last of a batch is worth taking
      for (std::size_t k = 0; k < todo.size(); ++k) {
        const bool superseded = todo[k].kind == Command::Kind::Seek && k + 1 < todo.size() &&
                                std::any_of(todo.begin() + static_cast<std::ptrdiff_t>(k) + 1, todo.end(),
                                            [](const Command& c) { return c.kind == Command::Kind::Seek; });
        if (!superseded) apply(todo[k]);  // queued edits are applied even when quitting
      }
      dirty = dirty || !todo.empty();
      if (quit) break;
    }
    // a recorded frame waits until the window has it
    if (e.record_wait && taken_.load(std::memory_order_relaxed)) e.record_wait = false;
    const bool seeking = e.seek_target >= 0;
    const bool throttled = !seeking && e.speed > 0 && steps_this_tick >= e.speed;
    const bool stepping = e.run && e.error.empty() && !e.record_wait &&
                          (seeking || (e.running && !e.run->done() && e.steps_left != 0));
    if (stepping && !throttled) {
      try {
        if (seeking) {
          step_toward_seek();
        } else {
          step_live();
          steps_done_.fetch_add(1, std::memory_order_relaxed);
          ++steps_this_tick;
          const std::int64_t step = e.run->sim().step_count();
          if (e.steps_left > 0 && --e.steps_left == 0) {
            e.running = false;
            post("paused at step " + step_text(step));
          }
          if (e.run->done()) e.running = false;
          if (e.record_every > 0 && step % e.record_every == 0) {
            publish(true);
            e.record_wait = true;
          }
        }
        dirty = true;
      } catch (const std::exception& ex) {
        e.error = ex.what();
        e.running = false;
        e.seek_target = -1;
        post("engine stopped: " + e.error);
      }
    }
    const auto now = Clock::now();
    if (stepping && !seeking) e.stepping_seconds += std::chrono::duration<double>(now - last).count();
    last = now;
    if (e.record_wait) {  // the window takes the recorded frame within a redraw
      std::unique_lock<std::mutex> lock(queue_mutex_);
      queue_cv_.wait_for(lock, std::chrono::milliseconds(1), [this] { return !queue_.empty() || quit_; });
      last = Clock::now();
      continue;
    }
    if (now >= next_publish) {
      // while stepping, a snapshot nobody has taken yet is not replaced (taken_); a seek's
      // states on the way are no moment to look at: they show its progress once a second
      const bool seek_quiet = seeking && e.seek_target >= 0 && now - e.seek_published < std::chrono::seconds(1);
      if (dirty && !seek_quiet && (!stepping || taken_.load(std::memory_order_relaxed))) {
        if (seeking) e.seek_published = now;
        publish();
        dirty = false;
      }
      steps_this_tick = 0;
      next_publish = now + tick;
      continue;
    }
    if (!stepping || throttled) {
      if (dirty && !stepping) {  // paused by a command or a Step's end: show it now
        publish();
        dirty = false;
      }
      // nothing to do until the next tick or a command
      std::unique_lock<std::mutex> lock(queue_mutex_);
      queue_cv_.wait_until(lock, next_publish, [this] { return !queue_.empty() || quit_; });
      last = Clock::now();
    }
  }
  publish();  // the final state, e.g. after a last queued save
}

void Worker::set_stage_key(const std::string& key, double value) {
  Engine& e = *engine_;
  const Stage* live = e.live_stage();
  const std::vector<std::string> keys =
      live ? std::visit([](const auto& kind) { return kind.live_keys(); }, live->params) : std::vector<std::string>{};
  if (std::find(keys.begin(), keys.end(), key) == keys.end()) {
    post("refused: " + key + " is not a live key of " + (live ? std::string(live->type()) + " stages" : "any stage left") +
         " (edit the scene file and press Reload)");
    return;
  }
  // the live edits take the scene file's ranges, from the one schema
  const schema::Key& k = *schema::find(live->type(), key);
  if (k.type != schema::Type::Number) {
    post("refused: " + key + " is not a number key");
    return;
  }
  if (!(value >= k.lo && value <= k.hi) || (key == "amplitude" && !(value > 0))) {
    post("refused: " + key + fmt(" = %g is out of range", value) + " (allowed " + k.range_text() + ", as in a scene file)");
    return;
  }
  // every stage of the kind takes it, as a scene file's edit would
  Scene& scene = e.run->live_scene();
  // a key set to the value it has changes nothing: no override recorded, the control not
  // rebuilt, so the run keeps every bit (the servo's restart would move the next step)
  bool same = true;
  for (std::size_t n = 0; n < scene.stages.size(); ++n)
    if (std::string(scene.stages[n].type()) == live->type())
      same = same && std::get<double>(k.get(scene, &scene.stages[n])) == value;
  if (same) {
    post(key + fmt(" = %g", value) + ": the run's value already; nothing changed");
    return;
  }
  for (std::size_t n = 0; n < scene.stages.size(); ++n) {
    if (std::string(scene.stages[n].type()) != live->type()) continue;
    record_override(scene, "stage." + std::to_string(n + 1) + "." + key + "=" + schema::toml_literal(value));
    k.set(scene, &scene.stages[n], schema::Value(value));
  }
  // a running stage of the kind takes the new settings now: resume() rebuilds its boundary control
  Protocol& protocol = e.run->protocol();
  const Stage* s = protocol.stage();
  if (s && std::string(s->type()) == live->type() && protocol.state().started)
    protocol.resume(protocol.state(), protocol.restart_points());
  post("set " + key + fmt(" = %g", value));
}

void Worker::apply(const Command& c) {
  Engine& e = *engine_;
  using K = Command::Kind;
  // what changes the run goes on from the cursor: the states after it are another branch's
  const bool edits = c.kind == K::Step || c.kind == K::SetStageKey || c.kind == K::SetTimeStep;
  try {
    if (edits && !e.replay && !e.at_head) branch_here();
    switch (c.kind) {
      case K::Play:
        if (e.replay && !e.exact) {  // the exact state first, then on from it
          seek(e.cursor, true);
          e.play_after_seek = e.seek_target >= 0;
          break;
        }
        if (!e.replay && !e.at_head) branch_here();
        if (e.seek_target >= 0) {
          e.play_after_seek = true;
          break;
        }
        e.running = true;
        e.steps_left = -1;
        e.rate_t0 = Clock::now();  // the rate counts running time only
        e.rate_steps0 = steps_done_.load(std::memory_order_relaxed);
        post("playing from step " + step_text(e.run->sim().step_count()));
        break;
      case K::Pause:
        if (e.running && e.run) post("paused at step " + step_text(e.run->sim().step_count()));
        e.running = false;
        e.play_after_seek = false;
        break;
      case K::Step:
        if (e.replay && !e.exact) {
          post("refused: the view shows a snapshot's files; press Exact state (E) to step from the cursor");
          break;
        }
        e.running = c.count > 0;
        e.steps_left = c.count;
        e.rate_t0 = Clock::now();
        e.rate_steps0 = steps_done_.load(std::memory_order_relaxed);
        break;
      case K::Speed:
        e.speed = std::max<std::int64_t>(0, c.count);
        break;
      case K::Restart:
        if (refuse_in_replay("Restart")) break;
        restart_engine(e.loaded);
        post("restarted " + e.loaded.name);
        break;
      case K::Reload: {
        if (refuse_in_replay("Reload")) break;
        // a bad file throws here and the run goes on; a preset sets its keys over the file's
        std::vector<std::string> preset;
        if (!c.path.empty()) preset.push_back("preset=\"" + c.path + "\"");
        Scene fresh = load_scene(e.path, preset);
        e.loaded = std::move(fresh);
        restart_engine(e.loaded);
        post("reloaded " + e.path + (c.path.empty() ? "" : " with preset " + c.path));
        break;
      }
      case K::SaveCheckpoint: {
        if (e.replay) {  // the replayed run stays as it is: a save of its state is a branch
          fork(c.path);
          break;
        }
        // a run directory that `ovallab run --resume` continues
        e.run->save(c.path);
        post("checkpoint at step " + step_text(e.run->sim().step_count()) + " saved to " + c.path +
             " (continue it headless with: ovallab run --resume " + c.path + ")");
        break;
      }
      case K::OpenCheckpoint: {
        if (refuse_in_replay("Open checkpoint")) break;
        // any run directory, from the CLI or a GUI save, continued here in memory
        Run::ResumeOptions r;
        r.write = false;
        r.threads = e.run->scene().threads;
        e.run = Run::resume(c.path, r);
        e.origin = c.path;
        new_run();
        post("opened " + c.path + " (" + e.run->scene().name + ") at step " + step_text(e.run->sim().step_count()));
        break;
      }
      case K::Tile: {
        if (refuse_in_replay("Tile")) break;
        const auto [kx, ky] = tile_counts(c.path);
        e.run->tile(kx, ky);
        new_run();
        post("tiled: " + std::to_string(kx) + " x " + std::to_string(ky) + " copies, " +
             std::to_string(e.run->sim().particles().size()) + " grains (Restart goes back to the scene)");
        break;
      }
      case K::SetStageKey:
        if (refuse_in_replay("a live edit")) break;
        set_stage_key(c.path, c.value);
        e.history.add(*e.run);  // the state after the edit: going back across it undoes it
        break;
      case K::SetGrainCount:
        post("refused: the grain count fixes the sample and every contact; edit [sample] in " + e.path +
             " and press Reload");
        break;
      case K::SetStiffness:
        post("refused: kn and kt set the critical step and the stored tangential forces; edit "
             "[material] in the scene file and press Reload");
        break;
      case K::SetTimeStep: {
        if (refuse_in_replay("a live edit")) break;
        const double crit = e.run->sim().critical_step().dt_s;
        if (!(c.value > 0) || c.value >= crit) {
          post(fmt("refused: dt = %.3g s", c.value) + fmt(" is not below the critical step %.3g s; ", crit) +
               "the leapfrog would blow up (force_unstable_dt in the scene file overrides this)");
          break;
        }
        if (c.value == e.run->sim().dt()) {  // the run's own: nothing changes, nothing is recorded
          post(fmt("dt = %.3g s", c.value) + ": the run's time step already; nothing changed");
          break;
        }
        e.run->sim().set_time_step(c.value);
        // the run's scene holds the dt it runs with, so a checkpoint saved now resumes at it
        // (the series' dt_s column shows from which step)
        e.run->live_scene().dt_s = c.value;
        e.run->live_scene().dt_fraction = 0.0;
        record_override(e.run->live_scene(), "time.dt_s=" + schema::toml_literal(c.value));
        e.history.add(*e.run);
        post(fmt("dt = %.3g s", c.value) + fmt(" (%.2f of the critical step)", c.value / crit));
        break;
      }
      case K::Seek:
        seek(c.count, c.value != 0);
        break;
      case K::Fork:
        fork(c.path);
        break;
      case K::SetHistory:
        e.history.set_budget_mb(c.value);
        e.history.set_every(c.count);
        if (e.run && e.history.empty() && !e.replay) e.history.add(*e.run);
        post(fmt("history: %.0f MB", e.history.budget_mb()) + ", an exact state every " + step_text(e.history.every()) +
             " steps");
        break;
      case K::RecordEvery:
        e.record_every = std::max<std::int64_t>(0, c.count);
        if (e.record_every > 0) {  // the movie starts with the state as it is
          publish(true);
          e.record_wait = true;
        }
        break;
    }
  } catch (const std::exception& ex) {
    post(std::string("failed: ") + ex.what());
  }
}

}  // namespace ovallab::gui
