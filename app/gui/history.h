// The window's history: a ring of exact states (keyframes, Run::Moment) of the run in memory,
// one every `every` steps and one after each edit, within a memory budget (the oldest go
// first). A step between two keyframes is reached by restoring the earlier one and stepping
// again: the engine gives the same bits whatever was done in between, so the state is the one
// the run had (MuJoCo simulate's ring, PhysX PVD's replay). No threads here: the worker owns it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <vector>

#include "ovallab/protocol/run.h"

namespace ovallab::gui {

class History {
 public:
  History(double budget_mb, std::int64_t every) : budget_bytes_(budget_mb * 1048576.0), every_(every) {}

  void set_budget_mb(double mb);
  void set_every(std::int64_t steps) { every_ = steps > 0 ? steps : 1; }
  double budget_mb() const { return budget_bytes_ / 1048576.0; }
  std::int64_t every() const { return every_; }
  bool enabled() const { return budget_bytes_ > 0; }

  // a keyframe is due after this step (a multiple of `every`)
  bool due(std::int64_t step) const { return enabled() && step % every_ == 0; }
  // keeps the run's state as it is now; a keyframe at the same step is replaced (the state
  // after an edit at that step), and the oldest go while the ring is over its budget (the
  // newest always stays)
  void add(const Run& run);
  // keeps the state as add() does, but among the others (a replay re-stepping through a run
  // it has partly kept): nothing when a keyframe of that step is there
  void insert(const Run& run);
  // the latest keyframe at or before `step` (nullptr when none)
  const Run::Moment* at_or_before(std::int64_t step) const;
  // forgets the keyframes after `step` (the run goes on from there: a new branch), or from it
  void drop_after(std::int64_t step);
  void drop_from(std::int64_t step);
  void clear();

  bool empty() const { return ring_.empty(); }
  std::size_t size() const { return ring_.size(); }
  std::int64_t first_step() const { return ring_.empty() ? 0 : ring_.front().step(); }
  std::int64_t last_step() const { return ring_.empty() ? 0 : ring_.back().step(); }
  std::size_t bytes() const { return bytes_; }
  std::vector<std::int64_t> steps() const;

 private:
  void trim();
  double budget_bytes_;
  std::int64_t every_;
  std::deque<Run::Moment> ring_;  // steps ascending
  std::size_t bytes_ = 0;
};

}  // namespace ovallab::gui
