#include "worker.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "frame_builder.h"
#include "ovallab/engine/error.h"
#include "ovallab/protocol/run.h"
#include "ovallab/protocol/schema.h"

namespace ovallab::gui {

double PanelNumbers::live_value(const std::string& key) const {
  for (const auto& l : live)
    if (l.key == key) return l.value;
  return std::nan("");
}

namespace {
using Clock = std::chrono::steady_clock;
constexpr std::size_t max_messages = 64;

std::string fmt(const char* f, double v) {
  char buf[160];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}
}  // namespace

struct Worker::Engine {
  std::string path;
  Scene loaded;  // as read from the file: restart goes back to it
  // the run in memory: its scene is the live copy that edits of the shear stages change
  std::unique_ptr<Run> run;

  bool running = false;
  std::int64_t steps_left = -1;
  std::int64_t speed = 0;
  std::string error;
  std::deque<std::string> messages;
  std::uint64_t message_count = 0;
  std::uint64_t serial = 0;

  // throughput over the last publish interval, counting running time only
  Clock::time_point rate_t0 = Clock::now();
  std::int64_t rate_steps0 = 0;
  double rate = 0;
  double stepping_seconds = 0;  // wall time spent stepping (and publishing) since the restart

  // the stage the panel speaks of: the one under way when it has `what`, else the first later
  // one that has, else (after the protocol) the first that has
  template <class Has> const Stage* stage_with(Has&& has) const {
    const auto& stages = run->scene().stages;
    const auto now = static_cast<std::size_t>(std::max(0, run->protocol().state().stage));
    for (std::size_t k = now; k < stages.size(); ++k)
      if (has(stages[k])) return &stages[k];
    for (std::size_t k = 0; k < std::min(now, stages.size()); ++k)
      if (has(stages[k])) return &stages[k];
    return nullptr;
  }
  // the stage whose live keys the panel shows
  const Stage* live_stage() const {
    return stage_with([](const Stage& s) { return !std::visit([](const auto& k) { return k.live_keys(); }, s.params).empty(); });
  }
};

Worker::Worker(const std::string& scene_path, bool play) : engine_(std::make_unique<Engine>()) {
  engine_->path = scene_path;
  engine_->loaded = load_scene(scene_path);
  restart_engine(engine_->loaded);
  engine_->running = play;
  publish();
  thread_ = std::thread([this] { loop(); });
}

Worker::~Worker() { stop(); }

void Worker::restart_engine(const Scene& scene) {
  Engine& e = *engine_;
  e.run = std::make_unique<Run>(scene);
  e.error.clear();
  e.steps_left = -1;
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
      for (const Command& c : todo) apply(c);  // queued edits are applied even when quitting
      dirty = dirty || !todo.empty();
      if (quit) break;
    }
    const bool throttled = e.speed > 0 && steps_this_tick >= e.speed;
    const bool stepping = e.running && !e.run->done() && e.error.empty() && e.steps_left != 0;
    if (stepping && !throttled) {
      try {
        e.run->step();
        for (const auto& ev : e.run->events()) post(ev.text);
        steps_done_.fetch_add(1, std::memory_order_relaxed);
        ++steps_this_tick;
        dirty = true;
        if (e.steps_left > 0 && --e.steps_left == 0) e.running = false;
        if (e.run->done()) e.running = false;
      } catch (const std::exception& ex) {
        e.error = ex.what();
        e.running = false;
        post("engine stopped: " + e.error);
      }
    }
    const auto now = Clock::now();
    if (stepping) e.stepping_seconds += std::chrono::duration<double>(now - last).count();
    last = now;
    if (now >= next_publish) {
      // while stepping, a snapshot nobody has taken yet is not replaced (taken_)
      if (dirty && (!stepping || taken_.load(std::memory_order_relaxed))) {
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
  try {
    switch (c.kind) {
      case K::Play:
        e.running = true;
        e.steps_left = -1;
        e.rate_t0 = Clock::now();  // the rate counts running time only
        e.rate_steps0 = steps_done_.load(std::memory_order_relaxed);
        break;
      case K::Pause:
        e.running = false;
        break;
      case K::Step:
        e.running = c.count > 0;
        e.steps_left = c.count;
        e.rate_t0 = Clock::now();
        e.rate_steps0 = steps_done_.load(std::memory_order_relaxed);
        break;
      case K::Speed:
        e.speed = std::max<std::int64_t>(0, c.count);
        break;
      case K::Restart:
        restart_engine(e.loaded);
        post("restarted " + e.loaded.name);
        break;
      case K::Reload: {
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
        // a run directory that `ovallab run --resume` continues
        e.run->save(c.path);
        post("checkpoint at step " + std::to_string(e.run->sim().step_count()) + " saved to " + c.path +
             " (continue it headless with: ovallab run --resume " + c.path + ")");
        break;
      }
      case K::OpenCheckpoint: {
        // any run directory, from the CLI or a GUI save, continued here in memory
        Run::ResumeOptions r;
        r.write = false;
        r.threads = e.run->scene().threads;
        e.run = Run::resume(c.path, r);
        e.error.clear();
        e.steps_left = -1;
        post("opened " + c.path + " (" + e.run->scene().name + ") at step " + std::to_string(e.run->sim().step_count()));
        break;
      }
      case K::Tile: {
        const auto [kx, ky] = tile_counts(c.path);
        e.run->tile(kx, ky);
        e.error.clear();
        post("tiled: " + std::to_string(kx) + " x " + std::to_string(ky) + " copies, " +
             std::to_string(e.run->sim().particles().size()) + " grains (Restart goes back to the scene)");
        break;
      }
      case K::SetStageKey:
        set_stage_key(c.path, c.value);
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
        const double crit = e.run->sim().critical_step().dt_s;
        if (!(c.value > 0) || c.value >= crit) {
          post(fmt("refused: dt = %.3g s", c.value) + fmt(" is not below the critical step %.3g s; ", crit) +
               "the leapfrog would blow up (force_unstable_dt in the scene file overrides this)");
          break;
        }
        e.run->sim().set_time_step(c.value);
        // the run's scene holds the dt it runs with, so a checkpoint saved now resumes at it
        // (the series' dt_s column shows from which step)
        e.run->live_scene().dt_s = c.value;
        e.run->live_scene().dt_fraction = 0.0;
        record_override(e.run->live_scene(), "time.dt_s=" + schema::toml_literal(c.value));
        post(fmt("dt = %.3g s", c.value) + fmt(" (%.2f of the critical step)", c.value / crit));
        break;
      }
    }
  } catch (const std::exception& ex) {
    post(std::string("failed: ") + ex.what());
  }
}

void Worker::publish() {
  Engine& e = *engine_;
  const Run& run = *e.run;
  const Protocol& protocol = run.protocol();
  auto snap = std::make_shared<Snapshot>();
  snap->serial = ++e.serial;
  // the plots show the stage under way (see stage_points)
  snap->frame = std::make_shared<render::Frame>(frame_from_run(run));

  PanelNumbers& p = snap->panel;
  p.scene_name = scene_title(run.scene());
  p.scene_path = e.path;
  p.stage = protocol.stage_label();
  p.phase = protocol.phase_label();
  p.stage_index = protocol.state().stage;
  p.n_stages = static_cast<int>(run.scene().stages.size());
  p.cycle = protocol.cycle_number();
  const Stage* st = protocol.stage();
  p.cyclic = st && st->traits().cyclic;
  if (const Stage* live = e.live_stage()) {
    p.live_kind = live->type();
    for (const auto& key : std::visit([](const auto& kind) { return kind.live_keys(); }, live->params)) {
      const schema::Key& k = *schema::find(live->type(), key);
      const schema::Value v = k.get(run.scene(), live);
      p.live.push_back({key, k.doc, k.unit, std::holds_alternative<double>(v) ? std::get<double>(v) : 0.0});
    }
  }
  // the cycles of the stage under way, or of the next cyclic one
  if (const Stage* s = e.stage_with([](const Stage& s) { return s.traits().cyclic; }))
    if (const schema::Key* c = schema::find(s->type(), "cycles"))
      p.cycles = static_cast<int>(std::get<std::int64_t>(c->get(run.scene(), s)));
  p.row = protocol.measure();
  p.n_particles = static_cast<std::int64_t>(run.sim().particles().size());
  p.threads = run.sim().threads();
  const ThreadPool::Stats pool = run.sim().pool_stats();
  p.split_loops = pool.split_loops;
  for (auto r : pool.ranges_by_thread) p.threads_used += r > 0;
  p.dt_s = run.sim().dt();
  p.dt_critical_s = run.sim().critical_step().dt_s;
  p.speed = e.speed;
  p.running = e.running;
  p.done = run.done();
  p.steps_left = e.steps_left;
  p.error = e.error;

  // particle-steps per second over the interval since the last publish
  const auto now = Clock::now();
  const std::int64_t steps = steps_done_.load(std::memory_order_relaxed);
  const double sec = std::chrono::duration<double>(now - e.rate_t0).count();
  if (steps > e.rate_steps0 && sec > 0)
    e.rate = static_cast<double>(steps - e.rate_steps0) * static_cast<double>(p.n_particles) / sec;
  else if (!e.running)
    e.rate = 0;
  e.rate_t0 = now;
  e.rate_steps0 = steps;
  p.particle_steps_per_s = e.rate;
  p.steps_done = steps;
  p.mean_particle_steps_per_s =
      e.stepping_seconds > 0 ? static_cast<double>(steps) * static_cast<double>(p.n_particles) / e.stepping_seconds : 0;

  snap->messages.assign(e.messages.begin(), e.messages.end());
  snap->message_count = e.message_count;

  std::shared_ptr<const Snapshot> old;
  {
    std::lock_guard<std::mutex> lock(snapshot_mutex_);
    old = std::move(snapshot_);
    snapshot_ = std::move(snap);
    taken_.store(false, std::memory_order_relaxed);
  }
  // `old` is released here, outside the lock (the window may still hold it)
}

}  // namespace ovallab::gui
