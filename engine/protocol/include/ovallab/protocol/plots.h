// The quantities stage kinds plot (StagePlot's x and y), with their axis labels and units:
// one table for the live plots of the GUI and the frames and for the report figures.
#pragma once

#include <string>
#include <vector>

#include "ovallab/files/series.h"

namespace ovallab {

struct PlotQuantity {
  const char* name;   // as a StagePlot names it
  const char* label;  // the axis label (light markup: _x subscripts)
  double (*value)(const SeriesRow&);  // in the plotted unit; null for "cycles" (from all rows)
};

// the quantity of that name, or null
const PlotQuantity* plot_quantity(const std::string& name);

// The quantity's values over rows of one stage, in order. "cycles" counts half cycles by
// their rows' (cycle, phase): each adds 0.5, spread over its steps (the half cycle under way
// by the length of the one before it), so r_u against cycles reads as against N.
std::vector<double> plot_values(const std::string& name, const std::vector<SeriesRow>& rows);

}  // namespace ovallab
