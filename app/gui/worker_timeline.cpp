// The timeline of the worker: going back to an exact state of the history (or of a replayed
// run, re-stepped), branching from it, and writing a branch as a run directory of its own.
#include <algorithm>
#include <chrono>
#include <cstdio>

#include "ovallab/engine/error.h"
#include "worker_engine.h"

namespace ovallab::gui {

namespace {
std::string ms_text(double ms) {
  char b[32];
  std::snprintf(b, sizeof b, "%.0f ms", ms);
  return b;
}
}  // namespace

bool Worker::refuse_in_replay(const char* what) {
  if (!engine_->replay) return false;
  post(std::string("refused: ") + what + " in a replay: the replayed run stays as it was (branch here, B, writes a new "
       "run directory that ovallab-gui --open continues and edits)");
  return true;
}

std::string Worker::exact_note(std::int64_t step) const {
  const Engine& e = *engine_;
  if (!e.replay) return {};
  const Replay& r = *e.replay;
  const bool from_checkpoint = r.checkpoint_step() >= 0 && step >= r.checkpoint_step();
  if (r.trials_end() >= 0 && step <= r.trials_end() && !from_checkpoint)
    return "the preparation ran trials (target_void_ratio): a step inside it may belong to a trial the run threw away, "
           "so exact states are re-stepped from step " + std::to_string(r.trials_end() + 1) + " on";
  return {};
}

void Worker::seek(std::int64_t target, bool exact) {
  Engine& e = *engine_;
  e.running = false;
  e.steps_left = -1;
  e.play_after_seek = false;
  e.seek_target = -1;
  if (e.replay) {
    e.cursor = std::clamp(target, e.replay->first_step(), e.replay->last_step());
    if (!exact) {
      e.exact = false;
      return;
    }
    if (const std::string why = exact_note(e.cursor); !why.empty()) {
      e.exact = false;
      post("refused: no exact state at step " + std::to_string(e.cursor) + ": " + why);
      return;
    }
    make_exact_run(e.cursor);
    target = e.cursor;
  } else {
    target = std::clamp(target, e.history.empty() ? e.head_step : e.history.first_step(), e.head_step);
    const std::int64_t now = e.run->sim().step_count();
    if (target == now && e.at_head) return;
    const Run::Moment* kf = e.history.at_or_before(target);
    if (!kf) {
      post("refused: no state kept at or before step " + std::to_string(target) +
           (e.history.enabled() ? " (the history starts at step " + std::to_string(e.history.first_step()) + ")"
                                : " (the history is off: give it a budget, --history-mb)"));
      return;
    }
    if (e.at_head) {  // leaving the newest state: its rows stay on the plots
      e.head_rows = e.run->series();
      e.head_step = now;
      e.at_head = false;
    }
    // from the keyframe, unless the state shown lies between it and the target
    e.seek_t0 = Clock::now();
    e.seek_steps = 0;
    if (!(now >= kf->step() && now <= target)) e.run->go_to(*kf, e.head_rows);
    if (!exact) {
      e.at_head = e.run->sim().step_count() == e.head_step;
      if (e.at_head) e.head_rows.clear();
      return;
    }
  }
  e.seek_target = target;
  e.seek_published = Clock::now();
  if (e.run->sim().step_count() >= target || e.run->done()) finish_seek();
}

void Worker::make_exact_run(std::int64_t target) {
  Engine& e = *engine_;
  const Replay& r = *e.replay;
  e.seek_t0 = Clock::now();
  e.seek_steps = 0;
  const std::int64_t now = e.run ? e.run->sim().step_count() : -1;
  const Run::Moment* kf = e.run ? e.history.at_or_before(target) : nullptr;
  const std::int64_t from_kf = kf ? kf->step() : -1;
  const std::int64_t from_cp = r.checkpoint_step() >= 0 && r.checkpoint_step() <= target ? r.checkpoint_step() : -1;
  // the nearest exact state before the target: the one shown, a keyframe, the checkpoint, or
  // the scene itself at step 0 (a run is a pure function of its scene and seed)
  const std::int64_t best = std::max({now <= target ? now : -1, from_kf, from_cp});
  if (best >= 0 && best == now) return;
  if (best >= 0 && best == from_kf) {
    e.run->go_to(*kf, r.rows());
    return;
  }
  Run::ResumeOptions o;
  o.write = false;  // nothing is written into the replayed directory
  if (best >= 0 && best == from_cp) {
    e.run = Run::resume(r.dir(), o);
    post("exact state from " + r.dir() + "/checkpoint.bin at step " + std::to_string(from_cp));
  } else {
    e.run = std::make_unique<Run>(r.files().scene);
    post("exact state: re-stepping the scene from step 0 to step " + std::to_string(target));
  }
  e.history.insert(*e.run);
}

void Worker::step_toward_seek() {
  Engine& e = *engine_;
  e.run->step();
  ++e.seek_steps;
  const std::int64_t step = e.run->sim().step_count();
  // a replay keeps what it passes; the live history has every keyframe of this branch already
  if (e.replay) {
    bool restarted = false;
    for (const auto& ev : e.run->events()) restarted = restarted || ev.kind == ProtocolEvent::Kind::Restart;
    if (restarted) e.history.add(*e.run);
    else if (e.history.due(step)) e.history.insert(*e.run);
  }
  if (step >= e.seek_target || e.run->done()) finish_seek();
}

void Worker::finish_seek() {
  Engine& e = *engine_;
  const std::int64_t step = e.run->sim().step_count();
  e.last_seek_ms = std::chrono::duration<double, std::milli>(Clock::now() - e.seek_t0).count();
  e.last_seek_steps = e.seek_steps;
  e.seek_target = -1;
  std::string how = e.seek_steps > 0 ? "re-stepped " + std::to_string(e.seek_steps) + " steps in " + ms_text(e.last_seek_ms)
                                     : "a kept state, " + ms_text(e.last_seek_ms);
  if (e.replay) {
    e.exact = true;
    e.cursor = step;
    // the state re-stepped agrees with the run's own row of this step (a check that costs nothing)
    const std::ptrdiff_t at = row_at(e.replay->rows(), step);
    if (e.seek_steps > 0 && at >= 0 && e.replay->rows()[static_cast<std::size_t>(at)].step == step)
      how += series_line(e.run->protocol().measure()) == series_line(e.replay->rows()[static_cast<std::size_t>(at)])
                 ? "; its measures are series.csv's row, to the last digit"
                 : "; its measures DIFFER from series.csv's row (was the run resumed with other keys?)";
  } else {
    e.at_head = step == e.head_step;
    if (e.at_head) e.head_rows.clear();
  }
  post("at step " + std::to_string(step) + " (exact: " + how + ")");
  if (e.play_after_seek) {
    e.play_after_seek = false;
    e.running = true;
    post("playing from step " + std::to_string(step));
  }
}

void Worker::branch_here() {
  Engine& e = *engine_;
  if (e.at_head || e.replay) return;
  const std::int64_t step = e.run->sim().step_count();
  e.history.drop_after(step);
  e.head_rows.clear();
  e.head_step = step;
  e.at_head = true;
  post("going on from step " + std::to_string(step) + ": the states after it are dropped");
}

void Worker::fork(const std::string& dir) {
  Engine& e = *engine_;
  if (e.seek_target >= 0) {
    post("refused: a seek is under way (to step " + std::to_string(e.seek_target) + "); branch once it is there");
    return;
  }
  if (!e.run || (e.replay && !e.exact)) {
    post("refused: the view shows a snapshot's files, which hold no contact history; press Exact state (E), then branch");
    return;
  }
  if (e.replay && e.replay->contains(dir)) {
    post("refused: " + dir + " lies inside the replayed run " + e.replay->dir() + ", which is never written; branch elsewhere");
    return;
  }
  const std::int64_t step = e.run->sim().step_count();
  e.run->fork(dir, e.origin + " at step " + std::to_string(step));
  post("branched at step " + std::to_string(step) + " into " + dir + " (continue it with: ovallab run --resume " + dir + ")");
}

}  // namespace ovallab::gui
