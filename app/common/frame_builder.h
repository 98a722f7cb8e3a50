// Engine state and run records to the renderer's immutable Frame: the one bridge between
// engine/ and render/, shared by the CLI and the GUI.
#pragma once

#include <string>
#include <vector>

#include "ovallab/engine/fabric.h"
#include "ovallab/protocol/run.h"
#include "ovallab/render/frame.h"

namespace ovallab {

render::SeriesPoint series_point(const SeriesRow& row);
std::vector<render::SeriesPoint> series_points(const std::vector<SeriesRow>& rows);

// the points of one protocol stage: the live plots show the stage under way, so that the
// large strains of compression do not squash the shear loops; rows of a grain gas (p below
// 1 % of the stage's largest) are left out
std::vector<render::SeriesPoint> stage_points(const std::vector<render::SeriesPoint>& all, int stage);

// The two roses of a fabric: contact normals (by count, and the mean normal force per
// direction) with the fit of a_c, and the grains' long axes with the fit of a_p.
std::vector<render::RoseView> rose_views(const Rose& rose);
// A stage kind's plots over the stage's rows as chart panels: one line per cycle (the last five
// in colour, earlier ones grey) or one line, its levels dashed, its marks, and "now" at the
// last row when `now`. A cyclic stage leaves out the rows of a grain gas, as stage_points.
std::vector<render::ChartPanel> stage_panels(const std::vector<StagePlot>& plots, const std::vector<SeriesRow>& stage_rows,
                                             bool cyclic, bool now);
// the panels of the stage under way of a run (none for a kind that draws the paper's figures)
std::vector<render::ChartPanel> run_panels(const Run& run);

// A frame of the current state (grains wrapped into the cell, chains as branch vectors).
render::Frame frame_from_simulation(const Simulation& sim, const Protocol& protocol,
                                    const std::vector<render::SeriesPoint>& series,
                                    const std::string& title);

// A frame of a run: its current state and the plots of the stage under way.
render::Frame frame_from_run(const Run& run);

// A frame from a saved snapshot directory (snapshots/<step>/) and the run's series.csv.
render::Frame frame_from_snapshot(const std::string& snapshot_dir,
                                  const std::vector<render::SeriesPoint>& series,
                                  const std::string& title);

}  // namespace ovallab
