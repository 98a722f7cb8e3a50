// Curves against curves: a run's cyclic shear against a reference's, on the same strain path.
// A DEM run is chaotic, so runs are compared as curves (q/p, Z and eps_v against eps_1, half
// cycle by half cycle) and at the reversals, never grain by grain.
#pragma once

#include <string>
#include <vector>

#include "ovallab/files/series.h"

namespace ovallab {

struct CurveErrors {
  double qp_rms = 0, qp_max = 0;      // q/p against eps_1
  double Z_rms = 0, Z_max = 0;        // Z against eps_1
  double epsv_rms = 0, epsv_max = 0;  // eps_v against eps_1
  double qp_reversal_max = 0;         // q/p at the ends of the half cycles
  double Z_reversal_max = 0;
  int half_cycles = 0;                // compared (the fewer of the two runs)
  int reversals = 0;                  // of those, the ones whose ends both runs reached
  int points = 0;                     // reference rows compared
};

// The rows of the cyclic shear stage `stage` of `run` against those of `reference`: in each
// half cycle (cycle and phase) the run's curves are interpolated at the reference's eps_1 over
// the strain range both cover. The ends of the half cycles (the reversals) are compared where
// both runs reached them: the last half cycle of a run that is not complete (run_files.h) is
// partial, so its last row is no reversal. Throws ovallab::Error when the two share no half
// cycle.
CurveErrors compare_shear(const std::vector<SeriesRow>& reference, const std::vector<SeriesRow>& run, int stage,
                          bool reference_complete = true, bool run_complete = true);

// the rows at the ends of the half cycles of `stage` (the reversals), in order; of a series that
// is not complete, the last half cycle's end is left out when it is the series' last row
std::vector<SeriesRow> reversal_rows(const std::vector<SeriesRow>& rows, int stage, bool complete = true);

}  // namespace ovallab
