#include "worker.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "frame_builder.h"
#include "ovallab/engine/error.h"
#include "ovallab/protocol/output.h"

namespace ovallab::gui {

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
  Scene scene;   // the live copy the protocol reads; live edits change its shear stages
  std::unique_ptr<Simulation> sim;
  std::unique_ptr<Protocol> protocol;
  std::vector<render::SeriesPoint> points;  // the plots
  std::vector<std::string> series_lines;    // series.csv rows, for checkpoints
  std::vector<ProtocolEvent> events;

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

  const CyclicShearStage* shear() const {
    const Stage* s = protocol->stage();
    if (s && s->kind == Stage::Kind::CyclicShear) return &s->shear;
    for (const auto& st : scene.stages)
      if (st.kind == Stage::Kind::CyclicShear) return &st.shear;
    return nullptr;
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
  e.protocol.reset();  // it refers to e.scene and *e.sim
  e.sim.reset();
  e.scene = scene;
  e.sim = std::make_unique<Simulation>(build_simulation(e.scene));
  e.sim->evaluate();  // contacts and stress of the initial state, for the first frame
  e.protocol = std::make_unique<Protocol>(e.scene, *e.sim);
  e.points.clear();
  e.series_lines.clear();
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
    const bool stepping = e.running && !e.protocol->done() && e.error.empty() && e.steps_left != 0;
    if (stepping && !throttled) {
      try {
        e.events.clear();
        e.protocol->step(e.events);
        for (auto& ev : e.events) {
          // a target-void-ratio trial starts again from the initial sample: drop its rows
          if (ev.kind == ProtocolEvent::Kind::Restart) {
            e.points.clear();
            e.series_lines.clear();
          }
          post(std::move(ev.text));
        }
        steps_done_.fetch_add(1, std::memory_order_relaxed);
        ++steps_this_tick;
        dirty = true;
        if (e.sim->step_count() % e.scene.output.series_every == 0 || e.protocol->done()) {
          const SeriesRow row = e.protocol->measure();
          e.points.push_back(series_point(row));
          e.series_lines.push_back(series_line(row));
        }
        if (e.steps_left > 0 && --e.steps_left == 0) e.running = false;
        if (e.protocol->done()) e.running = false;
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
      if (dirty) publish();
      dirty = false;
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

void Worker::set_shear_parameter(Command::Kind kind, double value) {
  Engine& e = *engine_;
  const char* name = kind == Command::Kind::SetLateralStress ? "lateral stress"
                     : kind == Command::Kind::SetStrainIncrement ? "strain increment"
                                                                   : "cycle amplitude";
  const bool ok = kind == Command::Kind::SetLateralStress ? value > 0 && value < 1e9
                  : kind == Command::Kind::SetStrainIncrement ? value > 0 && value <= 1e-4
                                                                : value > 0 && value < 0.5;
  if (!ok || !std::isfinite(value)) {
    post(std::string("refused: ") + name + fmt(" = %g is out of range", value) +
         (kind == Command::Kind::SetLateralStress ? " (0 < sigma_xx < 1 GPa)"
          : kind == Command::Kind::SetStrainIncrement ? " (0 < increment <= 1e-4 per step)"
                                                      : " (0 < amplitude < 0.5)"));
    return;
  }
  int changed = 0;
  for (auto& st : e.scene.stages) {
    if (st.kind != Stage::Kind::CyclicShear) continue;
    if (kind == Command::Kind::SetLateralStress) st.shear.lateral_stress_Pa = value;
    else if (kind == Command::Kind::SetStrainIncrement) st.shear.strain_increment = value;
    else {
      st.shear.amplitude = value;
      st.shear.q_over_p_limit = 0;  // the amplitude now decides the reversals
    }
    ++changed;
  }
  if (changed == 0) {
    post(std::string("refused: the scene has no cyclic shear stage to take a ") + name);
    return;
  }
  // a running shear stage takes the new settings now: resume() rebuilds its boundary control
  const Stage* s = e.protocol->stage();
  if (s && s->kind == Stage::Kind::CyclicShear && e.protocol->state().started)
    e.protocol->resume(e.protocol->state());
  post(std::string("set ") + name + fmt(" = %g", value));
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
        Scene fresh = load_scene(e.path);  // a bad file throws here and the run goes on
        e.loaded = std::move(fresh);
        restart_engine(e.loaded);
        post("reloaded " + e.path);
        break;
      }
      case K::SaveCheckpoint: {
        std::filesystem::create_directories(c.path);
        std::string csv = series_header() + "\n";
        for (const auto& l : e.series_lines) csv += l + "\n";
        write_file_atomic(c.path + "/series.csv", csv);
        Checkpoint cp;
        cp.engine = e.sim->save();
        cp.protocol = e.protocol->state();
        cp.series_bytes = static_cast<std::int64_t>(csv.size());
        write_checkpoint(c.path, cp);
        write_manifest(c.path, e.scene, *e.sim);
        post("checkpoint at step " + std::to_string(e.sim->step_count()) + " saved to " + c.path);
        break;
      }
      case K::OpenCheckpoint: {
        Checkpoint cp = read_checkpoint(c.path);
        if (cp.engine.state.size() != e.sim->particles().size()) {
          post("refused: " + c.path + " holds " + std::to_string(cp.engine.state.size()) +
               " grains, the scene has " + std::to_string(e.sim->particles().size()) +
               "; open the scene it was written from");
          break;
        }
        e.sim->restore(cp.engine);
        e.protocol->resume(cp.protocol);
        e.points.clear();
        e.series_lines.clear();
        const std::string csv = c.path + "/series.csv";
        if (std::filesystem::exists(csv)) {
          e.points = read_series_csv(csv, e.sim->step_count());
          std::ifstream in(csv);
          std::string line;
          std::getline(in, line);  // header
          while (std::getline(in, line) && e.series_lines.size() < e.points.size()) e.series_lines.push_back(line);
        }
        e.error.clear();
        e.steps_left = -1;
        post("opened checkpoint " + c.path + " at step " + std::to_string(e.sim->step_count()));
        break;
      }
      case K::SetLateralStress:
      case K::SetStrainIncrement:
      case K::SetAmplitude:
        set_shear_parameter(c.kind, c.value);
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
        const double crit = e.sim->critical_step().dt_s;
        if (!(c.value > 0) || c.value >= crit) {
          post(fmt("refused: dt = %.3g s", c.value) + fmt(" is not below the critical step %.3g s; ", crit) +
               "the leapfrog would blow up (force_unstable_dt in the scene file overrides this)");
          break;
        }
        e.sim->set_time_step(c.value);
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
  auto snap = std::make_shared<Snapshot>();
  snap->serial = ++e.serial;
  // the plots show the stage under way (see stage_points)
  auto frame = std::make_shared<render::Frame>(
      frame_from_simulation(*e.sim, *e.protocol, stage_points(e.points, e.protocol->state().stage), e.scene.name));
  snap->frame = std::move(frame);

  PanelNumbers& p = snap->panel;
  p.scene_name = e.scene.name;
  p.scene_path = e.path;
  p.stage = e.protocol->stage_label();
  p.phase = e.protocol->phase_label();
  p.stage_index = e.protocol->state().stage;
  p.n_stages = static_cast<int>(e.scene.stages.size());
  p.cycle = e.protocol->state().cycle;
  const Stage* st = e.protocol->stage();
  p.in_shear = st && st->kind == Stage::Kind::CyclicShear;
  if (const CyclicShearStage* sh = e.shear()) {
    p.cycles = sh->cycles;
    p.lateral_stress_Pa = sh->lateral_stress_Pa;
    p.strain_increment = sh->strain_increment;
    p.amplitude = sh->amplitude;
  }
  p.row = e.protocol->measure();
  p.n_particles = static_cast<std::int64_t>(e.sim->particles().size());
  p.threads = e.sim->threads();
  p.dt_s = e.sim->dt();
  p.dt_critical_s = e.sim->critical_step().dt_s;
  p.speed = e.speed;
  p.running = e.running;
  p.done = e.protocol->done();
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
  }
  // `old` is released here, outside the lock (the window may still hold it)
}

}  // namespace ovallab::gui
