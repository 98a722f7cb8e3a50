// The measures the paper discusses, read off a run's series: the state at the start of the
// cyclic shear and at each reversal, the loss of Z and Z_mech in each half cycle, the area of
// each q/p - eps_1 loop. One definition for the sweep summary and the Python module.
#pragma once

#include <string>
#include <vector>

#include "ovallab/files/series.h"

namespace ovallab {

struct ShearMeasures {
  int stage = -1;                  // the cyclic shear stage (-1: none)
  bool has_start = false;
  SeriesRow start;                 // the last row before the shear: the prepared state
  std::vector<SeriesRow> reversals;  // the rows at the ends of the half cycles, in order
  // Z and Z_mech lost in half cycle k: at its start (the start, or reversal k - 1) minus at
  // its end (reversal k); positive is a loss
  std::vector<double> Z_loss, Z_mech_loss;
  // the area of the q/p - eps_1 loop of each complete cycle: the closed integral of q/p d eps_1
  // (trapezoidal over the cycle's rows, closed by the line from its last row to its first):
  // positive for the clockwise loops of a dissipating cycle (loading above unloading)
  std::vector<double> loop_area;
};

// (a^c + a^n + a^t + a^l)_yy / 2 of a row, from its magnitudes and directions: the stress
// ratio the fabric predicts to first order (fabric.h)
double shear_measure_qp_fabric(const SeriesRow& row);

// the measures of the first cyclic shear stage of `rows`; `shear_stage` the index of the stage
ShearMeasures shear_measures(const std::vector<SeriesRow>& rows, int shear_stage);

// the summary columns of the measures, for up to `reversals` reversals and `reversals / 2`
// cycles (missing ones are empty): names, and the values of one run
std::vector<std::string> shear_measure_columns(int reversals);
std::vector<std::string> shear_measure_values(const ShearMeasures& m, int reversals);

}  // namespace ovallab
