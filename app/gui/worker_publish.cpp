// What the worker publishes: the frame and the numbers of the state shown, and where it lies
// on the timeline (worker.h).
#include <chrono>
#include <cmath>

#include "frame_builder.h"
#include "ovallab/protocol/schema.h"
#include "worker_engine.h"

namespace ovallab::gui {

void Worker::publish(bool record_frame) {
  Engine& e = *engine_;
  auto snap = std::make_shared<Snapshot>();
  snap->serial = ++e.serial;
  snap->record_frame = record_frame;
  PanelNumbers& p = snap->panel;
  p.scene_path = e.path;
  const bool engine_shown = e.run && (!e.replay || e.exact);
  if (engine_shown) {
    const Run& run = *e.run;
    const Protocol& protocol = run.protocol();
    // the plots show the stage under way (see stage_points), over the newest rows when the
    // cursor is back, or the replayed run's whole series
    if (!e.replay && e.at_head) {
      snap->frame = std::make_shared<render::Frame>(frame_from_run(run));
    } else {
      auto f = std::make_shared<render::Frame>(frame_from_simulation(run.sim(), protocol, {}, scene_title(run.scene())));
      plot_at_cursor(*f, run.scene(), e.rows(), run.sim().step_count());
      snap->frame = f;
    }
    p.scene_name = scene_title(run.scene());
    p.stage = protocol.stage_label();
    p.phase = protocol.phase_label();
    p.stage_index = protocol.state().stage;
    p.n_stages = static_cast<int>(run.scene().stages.size());
    p.cycle = protocol.cycle_number();
    const Stage* st = protocol.stage();
    p.cyclic = st && st->traits().cyclic;
    if (const Stage* live = e.live_stage(); live && !e.replay) {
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
    p.done = run.done();
  } else {
    // a replay's snapshot from its files, the numbers from the series row at the cursor
    Replay& r = *e.replay;
    const long long shot = r.nearest_snapshot(e.cursor);
    render::Frame f;
    try {
      if (shot >= 0) f = r.snapshot_frame(shot, e.cursor);
    } catch (const std::exception& ex) {
      post(std::string("failed: snapshot ") + std::to_string(shot) + ": " + ex.what());
    }
    f.title = scene_title(r.files().scene);
    plot_at_cursor(f, r.files().scene, r.rows(), e.cursor);
    snap->frame = std::make_shared<render::Frame>(std::move(f));
    p.scene_name = scene_title(r.files().scene) + " (replay)";
    const std::ptrdiff_t at = row_at(r.rows(), e.cursor);
    if (at >= 0) p.row = r.rows()[static_cast<std::size_t>(at)];
    const auto& stages = r.files().scene.stages;
    p.stage_index = p.row.stage;
    p.n_stages = static_cast<int>(stages.size());
    p.stage = snap->frame->stage_name.empty() && p.row.stage < p.n_stages ? stages[static_cast<std::size_t>(p.row.stage)].name
                                                                          : snap->frame->stage_name;
    p.phase = p.row.phase;
    p.cycle = p.row.cycle;
    p.cyclic = p.row.cycle > 0;
    if (p.row.stage < p.n_stages) {
      const Stage& s = stages[static_cast<std::size_t>(p.row.stage)];
      if (const schema::Key* c = schema::find(s.type(), "cycles"))
        p.cycles = static_cast<int>(std::get<std::int64_t>(c->get(r.files().scene, &s)));
    }
    p.n_particles = static_cast<std::int64_t>(snap->frame->particles.size());
    p.dt_s = p.row.dt_s;
    p.done = r.files().complete && e.cursor >= r.last_step();
  }
  p.speed = e.speed;
  p.running = e.running || e.seek_target >= 0;
  p.steps_left = e.steps_left;
  p.error = e.error;
  fill_timeline(snap->timeline);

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
    record_pending_.store(record_frame, std::memory_order_relaxed);
  }
  // `old` is released here, outside the lock (the window may still hold it)
}


void Worker::fill_timeline(TimelineNumbers& t) const {
  const Engine& e = *engine_;
  t.history_bytes = e.history.bytes();
  t.history_budget_mb = e.history.budget_mb();
  t.history_every = e.history.every();
  t.keyframes = e.history.steps();
  t.seeking_to = e.seek_target;
  t.last_seek_ms = e.last_seek_ms;
  t.last_seek_steps = e.last_seek_steps;
  t.record_every = e.record_every;
  if (e.replay) {
    const Replay& r = *e.replay;
    t.replay = true;
    t.replay_dir = r.dir();
    t.first = r.first_step();
    t.last = r.last_step();
    t.cursor = e.exact && e.run ? e.run->sim().step_count() : e.cursor;
    t.at_head = false;
    t.exact = e.exact && e.run;
    t.snapshot = t.exact ? -1 : r.nearest_snapshot(e.cursor);
    t.snapshots = r.snapshots();
    t.checkpoint_step = r.checkpoint_step();
    t.exact_note = exact_note(t.cursor);
    return;
  }
  const std::int64_t now = e.run->sim().step_count();
  t.first = e.history.empty() ? now : std::min(e.history.first_step(), now);
  t.last = std::max(e.head_step, now);
  t.cursor = now;
  t.at_head = e.at_head;
  t.exact = true;
}

}  // namespace ovallab::gui
