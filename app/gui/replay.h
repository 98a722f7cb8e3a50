// What the window shows of a run at a cursor: its plots over the whole series with "now" at
// the cursor (the live history and the replay alike), and a finished run's directory opened
// read-only (ovallab-gui --replay): its series, its snapshots, its checkpoint's step. Nothing
// here writes a file.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "ovallab/files/run_files.h"
#include "ovallab/render/frame.h"

namespace ovallab::gui {

// the last row at or before `step`, or -1
std::ptrdiff_t row_at(const std::vector<SeriesRow>& rows, std::int64_t step);

// The frame's plots over `rows` (a whole run, or the history's newest rows) for the stage of
// the cursor's row, with "now" at that row: the paper's four (f.series, f.now_index) or the
// stage kind's own panels.
void plot_at_cursor(render::Frame& f, const Scene& scene, const std::vector<SeriesRow>& rows, std::int64_t cursor);

// whether the scene's preparation may restart its trials (target_void_ratio): re-stepped from
// the start, a step inside it may belong to a trial the run threw away
bool first_stage_restarts(const Scene& scene);

class Replay {
 public:
  // reads scene.toml, series.csv and the snapshot list of a run directory, and the step of its
  // checkpoint; throws ovallab::Error naming what cannot be read
  explicit Replay(const std::string& dir);

  const std::string& dir() const { return dir_; }
  const RunFiles& files() const { return files_; }
  const std::vector<SeriesRow>& rows() const { return files_.series; }
  const std::vector<long long>& snapshots() const { return snapshots_; }
  std::int64_t checkpoint_step() const { return checkpoint_step_; }  // -1: none readable
  const std::string& checkpoint_problem() const { return checkpoint_problem_; }
  // the timeline's ends: the first and last row or snapshot
  std::int64_t first_step() const { return first_; }
  std::int64_t last_step() const { return last_; }
  // the snapshot nearest `step` (-1 when the run has none)
  long long nearest_snapshot(std::int64_t step) const;
  // the snapshot's grains and contacts from its files, the plots at `cursor`
  render::Frame snapshot_frame(long long snapshot, std::int64_t cursor);
  // the last step of the first stage's rows (exact states before it may lie in a discarded
  // trial when first_stage_restarts), -1 when the scene cannot restart
  std::int64_t trials_end() const { return trials_end_; }
  // `path` lies inside the run directory (nothing may be written there)
  bool contains(const std::string& path) const;

 private:
  std::string dir_, canonical_;
  RunFiles files_;
  std::vector<long long> snapshots_;
  std::int64_t checkpoint_step_ = -1, first_ = 0, last_ = 0, trials_end_ = -1;
  std::string checkpoint_problem_;
  // the last snapshot read (particles.csv of 8 192 grains takes tens of ms)
  long long cached_step_ = -1;
  std::shared_ptr<const render::Frame> cached_;
};

}  // namespace ovallab::gui
