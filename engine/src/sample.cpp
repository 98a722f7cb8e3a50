#include "ovallab/engine/sample.h"

#include <numbers>
#include <sstream>

#include "ovallab/engine/error.h"

namespace ovallab {

Sample make_grid_sample(const GridSampleSpec& spec) {
  if (spec.columns < 1 || spec.rows < 1) throw Error("the grid needs at least one column and one row");
  if (!(spec.a_min_m > 0.0) || spec.a_max_m < spec.a_min_m) {
    std::ostringstream m;
    m << "size distribution: need 0 < a_min <= a_max, got a_min = " << spec.a_min_m
      << " m, a_max = " << spec.a_max_m << " m";
    throw Error(m.str());
  }
  if (spec.aspect_ratio < 1.0) throw Error("aspect ratio must be >= 1 (a is the long half-axis)");
  if (spec.gap < 0.0) throw Error("grid gap must be >= 0 so that grains start apart");
  Sample s;
  Random rng(spec.seed);
  const double spacing = 2.0 * spec.a_max_m * (1.0 + spec.gap);
  const int n = spec.columns * spec.rows;
  s.state.resize(static_cast<std::size_t>(n));
  Eigen::Matrix2d H = Eigen::Matrix2d::Zero();
  H(0, 0) = spacing * spec.columns;
  H(1, 1) = spacing * spec.rows;
  s.cell.set(H);
  s.cell.thickness_m = spec.thickness_m;
  for (int row = 0; row < spec.rows; ++row) {
    for (int col = 0; col < spec.columns; ++col) {
      const auto p = static_cast<std::size_t>(row * spec.columns + col);
      const double a = rng.uniform(spec.a_min_m, spec.a_max_m);
      const double b = a / spec.aspect_ratio;
      const double r = spec.end_radius_ratio > 0.0 ? spec.end_radius_ratio * b : 0.0;
      s.particles.add(OvalShape::make(a, b, r), spec.density_kg_m3, spec.thickness_m);
      s.state.sx[p] = (col + 0.5) / spec.columns;
      s.state.sy[p] = (row + 0.5) / spec.rows;
      s.state.theta[p] = rng.uniform(0.0, std::numbers::pi);
    }
  }
  return s;
}

}  // namespace ovallab
