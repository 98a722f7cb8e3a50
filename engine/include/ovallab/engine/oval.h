// The four-arc oval of the OVAL program: two end arcs of radius r and two side arcs of radius
// R, joined without a kink. Body frame: long axis x, half-width a, half-height b <= a.
#pragma once

#include <array>

namespace ovallab {

// One circular arc of the oval boundary, in the body frame.
struct Arc {
  double cx = 0, cy = 0;   // centre (m)
  double radius = 0;       // (m)
  double ux = 1, uy = 0;   // outward normal at the middle of the arc
  double cos_half = 1;     // cosine of the half opening angle of the normal range
};

struct OvalShape {
  double a = 0;              // half-width, along the long axis (m)
  double b = 0;              // half-height (m)
  double end_radius = 0;     // r, radius of the end arcs (m)
  double side_radius = 0;    // R, radius of the side arcs (m)
  double alpha = 0;          // normal angle where end and side arcs meet (rad)
  bool disk = false;         // a == b: one circle, the fast path

  // Builds an oval; r <= 0 selects the default end radius b^2/a. Throws ovallab::Error for
  // a shape that cannot be built (b > a, r > b, r == b with a > b).
  static OvalShape make(double a, double b, double r = 0.0);

  double aspect_ratio() const { return a / b; }
  double bounding_radius() const { return a; }
  double area() const;           // (m^2)
  double polar_moment() const;   // J = integral of (x^2 + y^2) dA about the centre (m^4)
  // arcs in order: right end, top side, left end, bottom side
  std::array<Arc, 4> arcs() const;
  // largest lever arm of a normal force about the centre: |c_arc x n| <= |c_arc|
  double max_normal_lever() const;
};

}  // namespace ovallab
