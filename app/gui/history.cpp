#include "history.h"

#include <algorithm>

namespace ovallab::gui {

void History::set_budget_mb(double mb) {
  budget_bytes_ = std::max(0.0, mb) * 1048576.0;
  if (!enabled()) clear();
  trim();
}

void History::add(const Run& run) {
  if (!enabled()) return;
  const std::int64_t step = run.sim().step_count();
  // the state after an edit replaces the one before it at this step; later ones belong to
  // another branch
  drop_from(step);
  ring_.push_back(run.moment(ring_.empty() ? nullptr : &ring_.back()));
  bytes_ += ring_.back().bytes();
  trim();
}

void History::insert(const Run& run) {
  if (!enabled()) return;
  const std::int64_t step = run.sim().step_count();
  auto it = std::lower_bound(ring_.begin(), ring_.end(), step, [](const Run::Moment& m, std::int64_t s) { return m.step() < s; });
  if (it != ring_.end() && it->step() == step) return;
  const Run::Moment* before = it == ring_.begin() ? nullptr : &*std::prev(it);
  it = ring_.insert(it, run.moment(before));
  bytes_ += it->bytes();
  trim();
}

void History::trim() {
  while (ring_.size() > 1 && static_cast<double>(bytes_) > budget_bytes_) {
    bytes_ -= ring_.front().bytes();
    ring_.pop_front();
  }
}

const Run::Moment* History::at_or_before(std::int64_t step) const {
  // the ring is in step order: the last one not after `step`
  auto it = std::upper_bound(ring_.begin(), ring_.end(), step,
                             [](std::int64_t s, const Run::Moment& m) { return s < m.step(); });
  if (it == ring_.begin()) return nullptr;
  return &*std::prev(it);
}

void History::drop_after(std::int64_t step) {
  while (!ring_.empty() && ring_.back().step() > step) {
    bytes_ -= ring_.back().bytes();
    ring_.pop_back();
  }
}

void History::drop_from(std::int64_t step) { drop_after(step - 1); }

void History::clear() {
  ring_.clear();
  bytes_ = 0;
}

std::vector<std::int64_t> History::steps() const {
  std::vector<std::int64_t> out;
  out.reserve(ring_.size());
  for (const auto& m : ring_) out.push_back(m.step());
  return out;
}

}  // namespace ovallab::gui
