#include "replay.h"

#include <algorithm>
#include <filesystem>

#include "frame_builder.h"
#include "ovallab/engine/error.h"
#include "ovallab/files/output.h"
#include "ovallab/protocol/plots.h"
#include "ovallab/protocol/stages/compression.h"

namespace ovallab::gui {

namespace fs = std::filesystem;

std::ptrdiff_t row_at(const std::vector<SeriesRow>& rows, std::int64_t step) {
  const auto it = std::upper_bound(rows.begin(), rows.end(), step, [](std::int64_t s, const SeriesRow& r) { return s < r.step; });
  return (it - rows.begin()) - 1;
}

void plot_at_cursor(render::Frame& f, const Scene& scene, const std::vector<SeriesRow>& rows, std::int64_t cursor) {
  f.series.clear();
  f.panels.clear();
  f.now_index = -1;
  if (scene.stages.empty()) return;
  const std::ptrdiff_t at = row_at(rows, cursor);
  const int last = static_cast<int>(scene.stages.size()) - 1;
  const int stage = std::clamp(at >= 0 ? rows[static_cast<std::size_t>(at)].stage : 0, 0, last);
  // the stage's points as stage_points keeps them (a gas's rows left out), "now" the last one
  // not after the cursor
  double p_max = 0.0;
  for (const auto& r : rows)
    if (r.stage == stage) p_max = std::max(p_max, r.p_Pa);
  std::int64_t now = -1;
  for (const auto& r : rows) {
    if (r.stage != stage || r.p_Pa < 0.01 * p_max) continue;
    if (r.step <= cursor) now = static_cast<std::int64_t>(f.series.size());
    f.series.push_back(series_point(r));
  }
  f.now_index = std::max<std::int64_t>(0, now);
  const Stage& st = scene.stages[static_cast<std::size_t>(stage)];
  if (st.traits().paper_figures) return;
  const std::vector<SeriesRow> stage_rows = rows_of_stage(rows, stage);
  const std::vector<StagePlot> plots = stage_plots(scene, stage, stage_rows);
  f.panels = stage_panels(plots, stage_rows, st.traits().cyclic, false);
  if (at < 0 || rows[static_cast<std::size_t>(at)].stage != stage) return;
  // the rows the panels plot (stage_panels leaves a cyclic stage's gas out): some quantities
  // (the cycles N) follow from the rows before, so each is taken from the whole list
  std::vector<SeriesRow> shown;
  for (const auto& r : stage_rows)
    if (!st.traits().cyclic || r.p_Pa >= 0.01 * p_max) shown.push_back(r);
  const std::ptrdiff_t i = row_at(shown, cursor);
  if (i < 0) return;
  for (std::size_t k = 0; k < plots.size() && k < f.panels.size(); ++k) {
    f.panels[k].has_now = true;
    f.panels[k].now_x = plot_values(plots[k].x, shown)[static_cast<std::size_t>(i)];
    f.panels[k].now_y = plot_values(plots[k].y, shown)[static_cast<std::size_t>(i)];
  }
}

bool first_stage_restarts(const Scene& scene) {
  if (scene.stages.empty()) return false;
  const auto* c = scene.stages.front().as<CompressionStage>();
  return c && c->target_void_ratio > 0;
}

Replay::Replay(const std::string& dir) : dir_(dir) {
  files_ = read_run_files(dir);
  canonical_ = fs::canonical(dir).string();
  snapshots_ = snapshot_steps(dir);
  try {
    checkpoint_step_ = read_checkpoint(dir).engine.step;
  } catch (const std::exception& e) {
    checkpoint_problem_ = e.what();
  }
  if (files_.series.empty() && snapshots_.empty())
    throw Error("'" + dir + "' holds no series row and no snapshot yet: nothing to replay");
  first_ = files_.series.empty() ? snapshots_.front() : files_.series.front().step;
  last_ = files_.series.empty() ? snapshots_.back() : files_.series.back().step;
  if (!snapshots_.empty()) {
    first_ = std::min<std::int64_t>(first_, snapshots_.front());
    last_ = std::max<std::int64_t>(last_, snapshots_.back());
  }
  if (checkpoint_step_ >= 0) last_ = std::max(last_, checkpoint_step_);
  if (first_stage_restarts(files_.scene)) {
    trials_end_ = 0;
    for (const auto& r : files_.series)
      if (r.stage == 0) trials_end_ = r.step;
  }
}

long long Replay::nearest_snapshot(std::int64_t step) const {
  if (snapshots_.empty()) return -1;
  const auto it = std::lower_bound(snapshots_.begin(), snapshots_.end(), step);
  if (it == snapshots_.end()) return snapshots_.back();
  if (it == snapshots_.begin()) return *it;
  return step - *std::prev(it) <= *it - step ? *std::prev(it) : *it;
}

render::Frame Replay::snapshot_frame(long long snapshot, std::int64_t cursor) {
  if (snapshot != cached_step_ || !cached_) {
    cached_ = std::make_shared<const render::Frame>(
        frame_from_snapshot((fs::path(dir_) / "snapshots" / std::to_string(snapshot)).string(), {}, scene_title(files_.scene)));
    cached_step_ = snapshot;
  }
  render::Frame f = *cached_;
  plot_at_cursor(f, files_.scene, files_.series, cursor);
  return f;
}

bool Replay::contains(const std::string& path) const {
  std::error_code ec;
  const std::string p = fs::weakly_canonical(fs::absolute(path), ec).string();
  if (ec) return false;
  return p == canonical_ || p.rfind(canonical_ + "/", 0) == 0;
}

}  // namespace ovallab::gui
