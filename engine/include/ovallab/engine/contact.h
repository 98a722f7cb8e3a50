// Narrow phase and contact law: small pure functions, inlined into the force loop.
#pragma once

#include <cmath>

#include "ovallab/engine/particles.h"

namespace ovallab {

// Geometry of one contact, in a frame centred on grain A.
struct ContactGeometry {
  double overlap = 0;   // delta (m); the grains touch when > 0
  double nx = 0, ny = 0;  // unit normal from A to B
  double cx = 0, cy = 0;  // contact point relative to the centre of A (m)
  int kept_pairs = 0;     // arc pairs that passed the angle test (for tests and diagnostics)
};

namespace detail {

struct WorldArc {
  double cx, cy, radius, ux, uy, cos_half;
};

// the arcs of a grain that can face direction (dx, dy): only those whose normal range
// meets the half plane n.d > 0 (a contact normal always points from A towards B)
inline int facing_arcs(const GrainGeometry& g, double c, double s, double ox, double oy,
                       double dx, double dy, WorldArc* out) {
  if (g.disk) {
    out[0] = {ox, oy, g.end_radius, dx, dy, -1.0};
    return 1;
  }
  const double e1d = c * dx + s * dy;   // long axis . d
  const double e2d = -s * dx + c * dy;  // short axis . d
  int n = 0;
  const double eo = g.end_offset, so = g.side_offset;
  if (e1d > -g.sin_alpha)
    out[n++] = {ox + eo * c, oy + eo * s, g.end_radius, c, s, g.cos_alpha};
  if (e1d < g.sin_alpha)
    out[n++] = {ox - eo * c, oy - eo * s, g.end_radius, -c, -s, g.cos_alpha};
  if (e2d > -g.cos_alpha)
    out[n++] = {ox + so * s, oy - so * c, g.side_radius, -s, c, g.sin_alpha};
  if (e2d < g.cos_alpha)
    out[n++] = {ox - so * s, oy + so * c, g.side_radius, s, -c, g.sin_alpha};
  return n;
}

}  // namespace detail

// Contact of grain A (centre at the origin, orientation cos/sin ca, sa) with grain B (centre
// at the branch vector (lx, ly), orientation cb, sb). Over the arc pairs whose line of centres
// lies inside both arcs' normal ranges, the contact is the one with the smallest overlap
// rho_A + rho_B - |c_B - c_A|: the others are spurious stationary points of the overlap.
inline ContactGeometry oval_contact(const GrainGeometry& A, double ca, double sa,
                                    const GrainGeometry& B, double cb, double sb, double lx,
                                    double ly) {
  ContactGeometry out;
  out.overlap = -INFINITY;
  const double l = std::sqrt(lx * lx + ly * ly);
  if (l == 0.0) return out;
  const double dx = lx / l, dy = ly / l;
  // disk fast path: one pair of circles
  if (A.disk && B.disk) {
    out.overlap = A.end_radius + B.end_radius - l;
    out.kept_pairs = 1;
    out.nx = dx;
    out.ny = dy;
    const double s = 0.5 * (A.end_radius + l - B.end_radius);
    out.cx = s * dx;
    out.cy = s * dy;
    return out;
  }
  detail::WorldArc arcs_a[4], arcs_b[4];
  const int na = detail::facing_arcs(A, ca, sa, 0.0, 0.0, dx, dy, arcs_a);
  const int nb = detail::facing_arcs(B, cb, sb, lx, ly, -dx, -dy, arcs_b);
  // the angle test n.u >= cos_half without the square root: cos_half >= 0 for oval arcs, so
  // it reads D.u >= 0 and (D.u)^2 >= cos_half^2 |D|^2; a small slack keeps a normal that
  // lies exactly on a junction
  constexpr double kSlack = 1e-12;
  double best = INFINITY;
  for (int p = 0; p < na; ++p) {
    const auto& u = arcs_a[p];
    for (int q = 0; q < nb; ++q) {
      const auto& v = arcs_b[q];
      const double Dx = v.cx - u.cx, Dy = v.cy - u.cy;
      const double D2 = Dx * Dx + Dy * Dy;
      if (D2 == 0.0) continue;
      const double du = Dx * u.ux + Dy * u.uy, dv = -(Dx * v.ux + Dy * v.uy);
      if (u.cos_half >= 0.0 && (du < 0.0 || du * du < (u.cos_half * u.cos_half - kSlack) * D2)) continue;
      if (v.cos_half >= 0.0 && (dv < 0.0 || dv * dv < (v.cos_half * v.cos_half - kSlack) * D2)) continue;
      const double dist = std::sqrt(D2);
      const double delta = u.radius + v.radius - dist;
      ++out.kept_pairs;
      if (delta < best) {
        best = delta;
        out.overlap = delta;
        out.nx = Dx / dist;
        out.ny = Dy / dist;
        // midway between the two surface points along the normal
        const double s = 0.5 * (u.radius + dist - v.radius);
        out.cx = u.cx + s * out.nx;
        out.cy = u.cy + s * out.ny;
      }
    }
  }
  return out;
}

// Damping of the contact law (the local and global modes act on the grains instead).
struct ContactLaw {
  double kn = 1e8;          // normal stiffness (N/m)
  double kt = 1e8;          // tangential stiffness (N/m)
  double friction = 0.5;    // Coulomb coefficient mu
  double dashpot_ratio = 0; // normal viscous damping ratio zeta (0 = none)
};

struct ContactForce {
  double fn = 0;  // normal force on B, >= 0 (N)
  double ft = 0;  // tangential force on B along t = (-ny, nx) (N)
  bool sliding = false;
};

// Cundall-Strack: linear normal spring (no tension), incremental tangential spring along
// the current tangent, capped at mu fn. vn, vt: relative velocity of B's material point
// with respect to A's along n and t; m_eff: reduced mass (for the dashpot).
inline ContactForce linear_spring_slider(const ContactLaw& law, double overlap, double vn,
                                         double vt, double ft_old, double m_eff, double dt) {
  ContactForce f;
  double fn = law.kn * overlap;
  if (law.dashpot_ratio > 0.0) fn -= 2.0 * law.dashpot_ratio * std::sqrt(m_eff * law.kn) * vn;
  f.fn = fn > 0.0 ? fn : 0.0;
  if (law.friction > 0.0) {
    double ft = ft_old - law.kt * vt * dt;
    const double cap = law.friction * f.fn;
    if (std::fabs(ft) > cap) {
      ft = std::copysign(cap, ft);
      f.sliding = true;
    }
    f.ft = ft;
  }
  return f;
}

}  // namespace ovallab
