#include "ovallab/engine/sample.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <utility>
#include <sstream>

#include "ovallab/engine/error.h"
#include "ovallab/engine/memory.h"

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
  const std::vector<double> shapes = spec.aspect_ratios.empty() ? std::vector<double>{spec.aspect_ratio} : spec.aspect_ratios;
  for (double ar : shapes)
    if (!(ar >= 1.0) || !(ar <= 10.0)) throw Error("a mixture's aspect ratio " + std::to_string(ar) + " is not in 1 .. 10");
  std::vector<double> fractions = spec.number_fractions;
  if (fractions.empty()) fractions.assign(shapes.size(), 1.0 / static_cast<double>(shapes.size()));
  if (fractions.size() != shapes.size())
    throw Error("the mixture gives " + std::to_string(shapes.size()) + " aspect ratios and " + std::to_string(fractions.size()) +
                " number fractions: give one fraction per aspect ratio");
  double total = 0.0;
  for (double f : fractions) {
    if (!(f >= 0.0) || !(f <= 1.0)) throw Error("a mixture's number fraction " + std::to_string(f) + " is not in 0 .. 1");
    total += f;
  }
  if (std::fabs(total - 1.0) > 1e-9)
    throw Error("the mixture's number fractions add up to " + std::to_string(total) + ": make them add up to 1");
  if (spec.gap < 0.0) throw Error("grid gap must be >= 0 so that grains start apart");
  // about 1.5 kB a grain at the peak of a run (bench's peak RSS is 765 B a grain at 991 232
  // grains; building and the first neighbour list hold about twice that at once)
  const double grains = static_cast<double>(spec.columns) * static_cast<double>(spec.rows);
  check_memory(1500.0 * grains, "a sample of " + std::to_string(spec.columns) + " x " + std::to_string(spec.rows) + " grains",
               "give fewer columns and rows");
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
  // the shape of each grid point: exact counts (the largest remainders round up), in an order
  // shuffled by a stream of its own, so that the sizes and orientations do not depend on it
  std::vector<std::size_t> shape_of(static_cast<std::size_t>(n), 0);
  if (shapes.size() > 1) {
    std::vector<std::size_t> count(shapes.size());
    std::vector<std::pair<double, std::size_t>> rest;
    std::size_t given = 0;
    for (std::size_t k = 0; k < shapes.size(); ++k) {
      const double exact = fractions[k] * n;
      count[k] = static_cast<std::size_t>(std::floor(exact));
      given += count[k];
      rest.push_back({exact - std::floor(exact), k});
    }
    std::stable_sort(rest.begin(), rest.end(), [](const auto& u, const auto& v) { return u.first > v.first; });
    for (std::size_t r = 0; given < static_cast<std::size_t>(n); ++r, ++given) ++count[rest[r % rest.size()].second];
    std::size_t at = 0;
    for (std::size_t k = 0; k < shapes.size(); ++k)
      for (std::size_t c = 0; c < count[k]; ++c) shape_of[at++] = k;
    Random mix(spec.seed ^ 0x9e3779b97f4a7c15ull);
    for (std::size_t k = shape_of.size(); k > 1; --k) {  // Fisher-Yates
      const auto r = static_cast<std::size_t>(mix.uniform() * static_cast<double>(k));
      std::swap(shape_of[k - 1], shape_of[std::min(r, k - 1)]);
    }
  }
  for (int row = 0; row < spec.rows; ++row) {
    for (int col = 0; col < spec.columns; ++col) {
      const auto p = static_cast<std::size_t>(row * spec.columns + col);
      const double a = rng.uniform(spec.a_min_m, spec.a_max_m);
      const double b = a / shapes[shape_of[p]];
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
