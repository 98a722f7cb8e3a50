#include "ovallab/engine/oval.h"

#include <cmath>
#include <numbers>
#include <sstream>

#include "ovallab/engine/error.h"

namespace ovallab {
namespace {

constexpr double kPi = std::numbers::pi;

// sector of radius rho about centre (px, py), normal angles [t0, t1]: area and moment about O
struct SectorMoments {
  double area, polar_about_origin;
};

SectorMoments sector(double px, double py, double rho, double t0, double t1) {
  const double dt = t1 - t0;
  const double area = 0.5 * rho * rho * dt;
  if (area == 0.0) return {0.0, 0.0};
  const double j_centre = 0.25 * rho * rho * rho * rho * dt;
  // centroid lies on the bisector at 4 rho sin(dt/2) / (3 dt) from the centre
  const double dist = 4.0 * rho * std::sin(0.5 * dt) / (3.0 * dt);
  const double tm = 0.5 * (t0 + t1);
  const double gx = px + dist * std::cos(tm), gy = py + dist * std::sin(tm);
  // parallel axis theorem twice: centre -> centroid -> origin
  const double j = j_centre - area * dist * dist + area * (gx * gx + gy * gy);
  return {area, j};
}

}  // namespace

OvalShape OvalShape::make(double a, double b, double r) {
  if (!(a > 0.0) || !(b > 0.0) || !std::isfinite(a) || !std::isfinite(b)) {
    std::ostringstream m;
    m << "oval half-width a = " << a << " m and half-height b = " << b
      << " m must be positive and finite";
    throw Error(m.str());
  }
  if (b > a) {
    std::ostringstream m;
    m << "oval half-height b = " << b << " m exceeds half-width a = " << a
      << " m; the long axis is x, so give a >= b (aspect ratio a/b >= 1)";
    throw Error(m.str());
  }
  OvalShape s;
  s.a = a;
  s.b = b;
  // a disk within round-off: one circle, no arcs to join
  if (a - b <= 1e-12 * a) {
    s.b = a;
    s.end_radius = a;
    s.side_radius = a;
    s.alpha = 0.0;
    s.disk = true;
    return s;
  }
  if (r <= 0.0) r = b * b / a;
  if (r >= b) {
    std::ostringstream m;
    m << "end-arc radius r = " << r << " m must be smaller than the half-height b = " << b
      << " m (r = b would give straight sides); the default r = b^2/a = " << b * b / a << " m";
    throw Error(m.str());
  }
  s.end_radius = r;
  s.side_radius = (a * a - 2.0 * a * r + b * b) / (2.0 * (b - r));
  s.alpha = std::atan2(s.side_radius - b, a - r);
  return s;
}

double OvalShape::area() const {
  if (disk) return kPi * a * a;
  const double r = end_radius, R = side_radius;
  return 2.0 * alpha * r * r + (kPi - 2.0 * alpha) * R * R -
         (R - r) * (R - r) * std::sin(2.0 * alpha);
}

double OvalShape::polar_moment() const {
  if (disk) return 0.5 * kPi * a * a * a * a;
  // first quadrant = end sector + side sector - right triangle O, (a-r, 0), (0, -(R-b))
  const double r = end_radius, R = side_radius;
  const SectorMoments end = sector(a - r, 0.0, r, 0.0, alpha);
  const SectorMoments side = sector(0.0, -(R - b), R, alpha, 0.5 * kPi);
  const double l1 = a - r, l2 = R - b;
  const double tri_area = 0.5 * l1 * l2;
  const double tri_j = tri_area * (l1 * l1 + l2 * l2) / 6.0;
  return 4.0 * (end.polar_about_origin + side.polar_about_origin - tri_j);
}

std::array<Arc, 4> OvalShape::arcs() const {
  if (disk) {
    // one circle seen as four identical arcs, so callers need no special case
    const Arc c{0, 0, a, 1, 0, -1.0};
    return {c, c, c, c};
  }
  const double r = end_radius, R = side_radius;
  const double ce = std::cos(alpha), cs = std::sin(alpha);
  return {Arc{a - r, 0.0, r, 1.0, 0.0, ce}, Arc{0.0, -(R - b), R, 0.0, 1.0, cs},
          Arc{-(a - r), 0.0, r, -1.0, 0.0, ce}, Arc{0.0, R - b, R, 0.0, -1.0, cs}};
}

double OvalShape::max_normal_lever() const {
  if (disk) return 0.0;
  // end arc: (a-r) sin(phi), |phi| <= alpha; side arc: (R-b) cos(phi), phi >= alpha; both
  // peak at the junction, where they equal (R-r) sin(alpha) cos(alpha)
  return (side_radius - end_radius) * std::sin(alpha) * std::cos(alpha);
}

}  // namespace ovallab
