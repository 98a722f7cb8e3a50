// A run directory as the commands that read it see it (compare, figure, render, summarize,
// Python's read_run): its scene, its series checked against that scene (series.h), and whether
// the run is complete, so that a run still going, stopped or cut short is named as such.
#pragma once

#include <string>
#include <vector>

#include "ovallab/protocol/scene.h"
#include "ovallab/files/series.h"

namespace ovallab {

// What a test stage found (its kind's results: the cycles to liquefaction N_L, the cycle, step
// and r_u at which the criterion fired, ...), as result.json keeps it.
struct StageResults {
  int stage = 0;          // 0-based
  std::string type;       // the stage's kind
  std::vector<std::pair<std::string, double>> values;
};

struct RunFiles {
  std::string dir;
  Scene scene;
  std::vector<SeriesRow> series;
  bool complete = false;   // the manifest says the protocol finished and the series holds its last row
  std::string incomplete;  // why it is not complete ("" when it is), e.g. "it has not finished: ..."
};

// Reads and checks a run directory's scene.toml, series.csv and manifest.json. Throws
// ovallab::Error naming the file (and line) that cannot be read.
RunFiles read_run_files(const std::string& dir);

// result.json: the results of every stage that has some, from the run's series (written by a run
// at its end); read_results gives none when the file is absent and throws ovallab::Error naming
// the file when it is damaged
std::vector<StageResults> stage_results_of(const Scene& scene, const std::vector<SeriesRow>& series);
void write_results(const std::string& run_dir, const std::vector<StageResults>& results);
std::vector<StageResults> read_results(const std::string& run_dir);

// the steps of a run directory's snapshots (snapshots/<step>/), ascending; none when it has no
// snapshots/. A directory named by digits that are no step (past 64 bits) is refused by name.
std::vector<long long> snapshot_steps(const std::string& run_dir);

// the index of the scene's first stage that draws the paper's figures (its cyclic shear), or -1
int first_shear_stage(const Scene& scene);

}  // namespace ovallab
