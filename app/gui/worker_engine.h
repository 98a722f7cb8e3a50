// The worker's own state (worker.cpp, worker_timeline.cpp): touched by the worker thread only.
#pragma once

#include <chrono>
#include <deque>
#include <memory>
#include <string>
#include <vector>

#include "history.h"
#include "ovallab/protocol/run.h"
#include "replay.h"
#include "worker.h"

namespace ovallab::gui {

using Clock = std::chrono::steady_clock;

struct Worker::Engine {
  std::string path;
  Scene loaded;  // as read from the file: restart goes back to it
  std::string origin;  // the scene file or run directory a branch names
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

  // the history: keyframes of the run, and the newest rows while the cursor is back
  History history{1024, 1000};
  bool at_head = true;
  std::vector<SeriesRow> head_rows;  // when !at_head: the rows up to head_step
  std::int64_t head_step = 0;
  // an exact seek under way: the run steps (quietly) until it reaches seek_target
  std::int64_t seek_target = -1;
  Clock::time_point seek_t0, seek_published;
  std::int64_t seek_steps = 0;
  bool play_after_seek = false;
  double last_seek_ms = 0;
  std::int64_t last_seek_steps = 0;

  // a replay (--replay): the run directory's files; `run` is then the exact engine made on
  // request (null until then), shown when `exact`, else the snapshot at `cursor`
  std::shared_ptr<Replay> replay;
  bool exact = true;
  std::int64_t cursor = 0;

  // recording: a frame every record_every steps, the worker waiting until it is taken
  std::int64_t record_every = 0;
  bool record_wait = false;

  // the rows the plots show: the run's own at the head, the newest ones when scrubbed back
  const std::vector<SeriesRow>& rows() const {
    if (replay) return replay->rows();
    return at_head ? run->series() : head_rows;
  }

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

}  // namespace ovallab::gui
