#include "ovallab/engine/particles.h"

#include <algorithm>
#include <cmath>

namespace ovallab {

GrainGeometry grain_geometry(const OvalShape& s) {
  GrainGeometry g{};
  g.bounding_radius = s.a;
  g.radius[0] = s.end_radius;
  g.radius[1] = s.side_radius;
  g.offset[0] = s.disk ? 0.0 : s.a - s.end_radius;
  g.offset[1] = s.disk ? 0.0 : s.b - s.side_radius;
  g.cos_half[0] = s.disk ? -1.0 : std::cos(s.alpha);
  g.cos_half[1] = std::sin(s.alpha);
  g.kind = s.disk ? ShapeKind::Disk : ShapeKind::Oval;
  return g;
}

void ParticleTable::add(const OvalShape& s, double density_kg_m3, double thickness_m) {
  shape.push_back(s);
  geometry.push_back(grain_geometry(s));
  const double m = density_kg_m3 * thickness_m * s.area();
  const double i = density_kg_m3 * thickness_m * s.polar_moment();
  mass_kg.push_back(m);
  inv_mass.push_back(1.0 / m);
  inertia_kg_m2.push_back(i);
  inv_inertia.push_back(1.0 / i);
}

double ParticleTable::max_bounding_radius() const {
  double r = 0.0;
  for (const auto& g : geometry) r = std::max(r, g.bounding_radius);
  return r;
}

double ParticleTable::total_area() const {
  double a = 0.0;
  for (const auto& s : shape) a += s.area();
  return a;
}

void ParticleState::resize(std::size_t n) {
  for (auto* v : {&sx, &sy, &theta, &vx, &vy, &omega, &fx, &fy, &torque, &sin_theta}) v->assign(n, 0.0);
  cos_theta.assign(n, 1.0);
  n_contacts.assign(n, 0);
}

}  // namespace ovallab
