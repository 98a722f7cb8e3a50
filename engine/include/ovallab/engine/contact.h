// Narrow phase: small pure functions, inlined into the force loop (the contact law: contact_law.h).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "ovallab/engine/pairs.h"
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
  int index;  // 0 right end, 1 top side, 2 left end, 3 bottom side (a disk: 0)
};

// arc `index` of a grain centred at (ox, oy) with orientation cos/sin c, s
inline WorldArc arc_in_world(const GrainGeometry& g, double c, double s, double ox, double oy, int index) {
  // the arc's axis in the grain's frame: (1, 0), (0, 1), (-1, 0), (0, -1)
  static constexpr double kAxisX[4] = {1.0, 0.0, -1.0, 0.0}, kAxisY[4] = {0.0, 1.0, 0.0, -1.0};
  const double bx = kAxisX[index], by = kAxisY[index];
  const double ux = c * bx - s * by, uy = s * bx + c * by;
  const int k = index & 1;
  const double off = g.offset[k];
  return {ox + off * ux, oy + off * uy, g.radius[k], ux, uy, g.cos_half[k], index};
}

// the arcs of a grain that can face direction (dx, dy): only those whose normal range
// meets the half plane n.d > 0 (a contact normal always points from A towards B)
inline int facing_arcs(const GrainGeometry& g, double c, double s, double ox, double oy,
                       double dx, double dy, WorldArc* out) {
  if (g.kind == ShapeKind::Disk) {
    out[0] = arc_in_world(g, c, s, ox, oy, 0);
    return 1;
  }
  const double e1d = c * dx + s * dy;   // long axis . d
  const double e2d = -s * dx + c * dy;  // short axis . d
  const double cos_alpha = g.cos_half[0], sin_alpha = g.cos_half[1];
  int n = 0;
  if (e1d > -sin_alpha) out[n++] = arc_in_world(g, c, s, ox, oy, 0);
  if (e2d > -cos_alpha) out[n++] = arc_in_world(g, c, s, ox, oy, 1);
  if (e1d < sin_alpha) out[n++] = arc_in_world(g, c, s, ox, oy, 2);
  if (e2d < cos_alpha) out[n++] = arc_in_world(g, c, s, ox, oy, 3);
  return n;
}

// the one arc whose normal range holds direction d
inline int primary_arc(const GrainGeometry& g, double c, double s, double dx, double dy) {
  if (g.kind == ShapeKind::Disk) return 0;
  const double e1d = c * dx + s * dy, e2d = -s * dx + c * dy;
  if (std::fabs(e1d) >= g.cos_half[0]) return e1d >= 0 ? 0 : 2;
  return e2d >= 0 ? 1 : 3;
}

// the angle test n.u >= cos_half without the square root: cos_half >= 0 for oval arcs, so it
// reads D.u >= 0 and (D.u)^2 >= cos_half^2 |D|^2; a small slack keeps a normal that lies
// exactly on a junction
inline bool inside_range(const WorldArc& a, double Dx, double Dy, double D2) {
  constexpr double kSlack = 1e-12;
  if (a.cos_half < 0.0) return true;
  const double du = Dx * a.ux + Dy * a.uy;
  return du >= 0.0 && du * du >= (a.cos_half * a.cos_half - kSlack) * D2;
}

}  // namespace detail

// The support distance of a grain in the unit direction (ux, uy): how far it reaches from its
// centre along it, max p.u over its outline. The support point lies on the arc whose normal
// range holds u, so it is that arc's centre along u plus its radius.
inline double support_distance(const GrainGeometry& g, double c, double s, double ux, double uy) {
  const int k = detail::primary_arc(g, c, s, ux, uy);
  const detail::WorldArc a = detail::arc_in_world(g, c, s, 0.0, 0.0, k);
  return a.cx * ux + a.cy * uy + a.radius;
}

// The contact by arcs ia of A and ib of B, if they give it (see oval_contact below): true
// with the geometry in out when both arcs' normal ranges hold the line of their centres and
// the overlap is at most the rolling radius r_A + r_B; false when the pair must be searched.
// Scalar locals only, for the force loop's common case: a contact keeps its arcs.
[[gnu::always_inline]] inline bool kept_arc_contact(const GrainGeometry& A, double ca, double sa,
                                                   const GrainGeometry& B, double cb, double sb,
                                                   double lx, double ly, int ia, int ib,
                                                   ContactGeometry& out) {
  static constexpr double kAxisX[4] = {1.0, 0.0, -1.0, 0.0}, kAxisY[4] = {0.0, 1.0, 0.0, -1.0};
  const int ka = ia & 1, kb = ib & 1;
  const double uax = ca * kAxisX[ia] - sa * kAxisY[ia], uay = sa * kAxisX[ia] + ca * kAxisY[ia];
  const double ubx = cb * kAxisX[ib] - sb * kAxisY[ib], uby = sb * kAxisX[ib] + cb * kAxisY[ib];
  const double acx = 0.0 + A.offset[ka] * uax, acy = 0.0 + A.offset[ka] * uay;
  const double bcx = lx + B.offset[kb] * ubx, bcy = ly + B.offset[kb] * uby;
  const double Dx = bcx - acx, Dy = bcy - acy, D2 = Dx * Dx + Dy * Dy;
  if (!(D2 > 0.0)) return false;
  constexpr double kSlack = 1e-12;  // as in detail::inside_range
  const double cha = A.cos_half[ka], chb = B.cos_half[kb];
  const double dua = Dx * uax + Dy * uay, dub = -Dx * ubx + -Dy * uby;
  if (!(cha < 0.0 || (dua >= 0.0 && dua * dua >= (cha * cha - kSlack) * D2))) return false;
  if (!(chb < 0.0 || (dub >= 0.0 && dub * dub >= (chb * chb - kSlack) * D2))) return false;
  const double ra = A.radius[ka], rb = B.radius[kb];
  const double dist = std::sqrt(D2);
  const double overlap = ra + rb - dist;
  if (!(overlap <= A.radius[0] + B.radius[0])) return false;
  out.overlap = overlap;
  out.nx = Dx / dist;
  out.ny = Dy / dist;
  const double s = 0.5 * (ra + dist - rb);
  out.cx = acx + s * out.nx;
  out.cy = acy + s * out.ny;
  out.kept_pairs = 1;
  return true;
}

// Contact of grain A (centre at the origin, orientation cos/sin ca, sa) with grain B (centre
// at the branch vector (lx, ly), orientation cb, sb). Over the arc pairs whose line of centres
// lies inside both arcs' normal ranges, the contact is the one with the smallest overlap
// rho_A + rho_B - |c_B - c_A|: the others are spurious stationary points of the overlap.
//
// Early exit, exact: a kept pair with overlap delta puts the point delta n of the boundary of
// S = A - B at distance delta from the origin, with n its normal. The smallest curvature
// radii of A and B are their end radii, so by Blaschke's rolling theorem a disk of radius
// r_A + r_B rolls inside S; when delta <= r_A + r_B the origin lies in the disk tangent at
// that point, no point of the boundary of S is closer, and delta is the penetration depth.
// A kept pair with delta <= 0 likewise proves the minimum is not positive: no contact.
// Only deeper overlaps scan every pair. Exhaustive = true always scans (tests, diagnostics).
// A disk is an oval of one arc, so this also serves a disk against an oval.
template <bool Exhaustive = false>
[[gnu::always_inline]] inline ContactGeometry oval_contact(const GrainGeometry& A, double ca, double sa,
                                    const GrainGeometry& B, double cb, double sb, double lx,
                                    double ly, std::uint8_t* arc_hint = nullptr) {
  ContactGeometry out;
  out.overlap = -INFINITY;
  const double rolling = A.radius[0] + B.radius[0];
  const auto record = [&](const detail::WorldArc& u, const detail::WorldArc& v, double Dx, double Dy, double D2) {
    const double dist = std::sqrt(D2);
    out.overlap = u.radius + v.radius - dist;
    out.nx = Dx / dist;
    out.ny = Dy / dist;
    // midway between the two surface points along the normal
    const double s = 0.5 * (u.radius + dist - v.radius);
    out.cx = u.cx + s * out.nx;
    out.cy = u.cy + s * out.ny;
  };
  // a kept pair with an overlap below the rolling radius is the contact (see above)
  const auto try_pair = [&](int ia, int ib) {
    if (!kept_arc_contact(A, ca, sa, B, cb, sb, lx, ly, ia, ib, out)) return false;
    if (arc_hint) *arc_hint = static_cast<std::uint8_t>(ia << 2 | ib);
    return true;
  };
  // the arcs of the last step's contact: a contact keeps its arcs for many steps
  if (!Exhaustive && arc_hint && *arc_hint != kNoArcs && try_pair(*arc_hint >> 2, *arc_hint & 3))
    return out;
  const double l = std::sqrt(lx * lx + ly * ly);
  if (l == 0.0) return out;
  const double dx = lx / l, dy = ly / l;
  if (!Exhaustive) {
    // most new contacts are between the arcs that face along the branch vector
    if (try_pair(detail::primary_arc(A, ca, sa, dx, dy), detail::primary_arc(B, cb, sb, -dx, -dy))) return out;
  }
  detail::WorldArc arcs_a[4], arcs_b[4];
  const int na = detail::facing_arcs(A, ca, sa, 0.0, 0.0, dx, dy, arcs_a);
  const int nb = detail::facing_arcs(B, cb, sb, lx, ly, -dx, -dy, arcs_b);
  double best = INFINITY;
  for (int p = 0; p < na; ++p) {
    const auto& u = arcs_a[p];
    for (int q = 0; q < nb; ++q) {
      const auto& v = arcs_b[q];
      const double Dx = v.cx - u.cx, Dy = v.cy - u.cy;
      const double D2 = Dx * Dx + Dy * Dy;
      if (D2 == 0.0) continue;
      if (!detail::inside_range(u, Dx, Dy, D2) || !detail::inside_range(v, -Dx, -Dy, D2)) continue;
      ++out.kept_pairs;
      const double delta = u.radius + v.radius - std::sqrt(D2);
      if (delta < best) {
        best = delta;
        record(u, v, Dx, Dy, D2);
        if (arc_hint) *arc_hint = static_cast<std::uint8_t>(u.index << 2 | v.index);
      }
      if (!Exhaustive && delta <= rolling) return out;
    }
  }
  return out;
}

// Two disks: one pair of circles along the branch vector.
[[gnu::always_inline]] inline ContactGeometry disk_contact(const GrainGeometry& A, const GrainGeometry& B,
                                                           double lx, double ly) {
  ContactGeometry out;
  out.overlap = -INFINITY;
  const double l = std::sqrt(lx * lx + ly * ly);
  if (l == 0.0) return out;
  const double dx = lx / l, dy = ly / l;
  out.overlap = A.radius[0] + B.radius[0] - l;
  out.kept_pairs = 1;
  out.nx = dx;
  out.ny = dy;
  const double s = 0.5 * (A.radius[0] + l - B.radius[0]);
  out.cx = s * dx;
  out.cy = s * dy;
  return out;
}

// The shape seam: the contact of two grains of any kinds (arguments as for oval_contact).
// A scene of one kind takes one branch every time, which the processor predicts.
[[gnu::always_inline]] inline ContactGeometry shape_contact(const GrainGeometry& A, double ca, double sa,
                                                            const GrainGeometry& B, double cb, double sb,
                                                            double lx, double ly, std::uint8_t* arc_hint) {
  if (A.kind == ShapeKind::Disk && B.kind == ShapeKind::Disk) return disk_contact(A, B, lx, ly);
  return oval_contact(A, ca, sa, B, cb, sb, lx, ly, arc_hint);
}

}  // namespace ovallab
