// Small scenes built inline for the engine tests.
#pragma once

#include <cmath>
#include <vector>

#include "ovallab/engine/packing.h"
#include "ovallab/engine/sample.h"
#include "ovallab/engine/simulation.h"

namespace ovallab::test {

// Boundary points of an oval (body frame), counter-clockwise from the +x end, with about
// `per_radian` points per radian of normal angle on each arc.
inline std::vector<Eigen::Vector2d> oval_polygon(const OvalShape& s, int per_radian) {
  std::vector<Eigen::Vector2d> pts;
  const auto arcs = s.arcs();
  const double pi = 3.14159265358979323846;
  // normal-angle ranges of right end, top side, left end, bottom side
  const double al = s.alpha;
  const double lo[4] = {-al, al, pi - al, pi + al};
  const double hi[4] = {al, pi - al, pi + al, 2 * pi - al};
  for (int k = 0; k < 4; ++k) {
    if (s.disk && k > 0) break;
    const double t0 = s.disk ? 0.0 : lo[k], t1 = s.disk ? 2 * pi : hi[k];
    const int n = std::max(8, static_cast<int>(per_radian * (t1 - t0)));
    for (int q = 0; q < n; ++q) {
      const double t = t0 + (t1 - t0) * q / n;
      pts.emplace_back(arcs[k].cx + arcs[k].radius * std::cos(t),
                       arcs[k].cy + arcs[k].radius * std::sin(t));
    }
  }
  return pts;
}

// Builds a state for grains at world positions (x, y, theta) in a square cell of side L.
inline Sample hand_sample(double L, const std::vector<OvalShape>& shapes,
                          const std::vector<Eigen::Vector3d>& xyt, double density = 2650) {
  Sample s;
  Eigen::Matrix2d H = Eigen::Matrix2d::Identity() * L;
  s.cell.set(H);
  s.state.resize(shapes.size());
  for (std::size_t p = 0; p < shapes.size(); ++p) {
    s.particles.add(shapes[p], density, 1.0);
    s.state.sx[p] = xyt[p].x() / L;
    s.state.sy[p] = xyt[p].y() / L;
    s.state.theta[p] = xyt[p].z();
  }
  return s;
}

inline Material frictionless_undamped() {
  Material m;
  m.friction = 0.0;
  m.damping = DampingMode::None;
  m.damping_coefficient = 0.0;
  return m;
}

// A grid sample under isotropic servo control towards `pressure` (strain rate capped at
// `max_rate` per step), not yet run.
inline Simulation compressing(int columns, int rows, double aspect, double pressure, int threads,
                              std::uint64_t seed, double friction, double max_rate) {
  PackingSpec spec;
  spec.grid.columns = columns;
  spec.grid.rows = rows;
  spec.grid.aspect_ratio = aspect;
  spec.grid.seed = seed;
  spec.friction = friction;
  spec.pressure_Pa = pressure;
  spec.max_strain_increment = max_rate;
  spec.threads = threads;
  return compressing_packing(spec);
}

// A small dense periodic packing: a grid sample compressed isotropically by the servo to
// `pressure` and left to settle.
inline Simulation dense_packing(int columns, int rows, double aspect, double pressure,
                                int threads = 1, std::uint64_t seed = 7,
                                double friction = 0.0) {
  Simulation sim = compressing(columns, rows, aspect, pressure, threads, seed, friction, 1e-5);
  // compress, then wait for static equilibrium at the target stress
  for (int block = 0; block < 300; ++block) {
    sim.run(1000);
    const auto& st = sim.stress();
    const bool at_stress = std::fabs(st.sigma(0, 0) / pressure - 1) < 0.01 &&
                           std::fabs(st.sigma(1, 1) / pressure - 1) < 0.01;
    if (at_stress && unbalanced_force_ratio(sim.state(), st) < 0.01) break;
  }
  return sim;
}

// The grains' kinetic energy at the middle of the step from `before` to `after` (leapfrog: the
// velocities the springs' energy at the step's start pairs with)
inline double midstep_kinetic_J(const Simulation& sim, const ParticleState& before, const ParticleState& after) {
  double K = 0;
  for (std::size_t p = 0; p < after.size(); ++p) {
    const double vx = 0.5 * (before.vx[p] + after.vx[p]), vy = 0.5 * (before.vy[p] + after.vy[p]);
    const double w = 0.5 * (before.omega[p] + after.omega[p]);
    K += 0.5 * sim.particles().mass_kg[p] * (vx * vx + vy * vy) + 0.5 * sim.particles().inertia_kg_m2[p] * w * w;
  }
  return K;
}

}  // namespace ovallab::test
