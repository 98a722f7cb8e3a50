// Narrow phase against an independent brute force: the penetration depth of two dense
// polygons, as the distance from the origin to the boundary of their Minkowski difference.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "helpers.h"
#include "ovallab/engine/contact.h"

namespace ovallab {
namespace {

using Vec = Eigen::Vector2d;

std::vector<Vec> world_polygon(const OvalShape& s, double x, double y, double theta) {
  auto p = test::oval_polygon(s, 3000);
  const double c = std::cos(theta), sn = std::sin(theta);
  for (auto& v : p) v = Vec(x + c * v.x() - sn * v.y(), y + sn * v.x() + c * v.y());
  return p;
}

// start at the lowest (then leftmost) vertex, keep counter-clockwise order
std::vector<Vec> from_bottom(std::vector<Vec> p) {
  const auto it = std::min_element(p.begin(), p.end(), [](const Vec& u, const Vec& v) {
    return u.y() < v.y() || (u.y() == v.y() && u.x() < v.x());
  });
  std::rotate(p.begin(), it, p.end());
  return p;
}

double cross(const Vec& u, const Vec& v) { return u.x() * v.y() - u.y() * v.x(); }

// Minkowski sum of convex counter-clockwise polygons by merging edges by angle.
std::vector<Vec> minkowski(std::vector<Vec> P, std::vector<Vec> Q) {
  P = from_bottom(std::move(P));
  Q = from_bottom(std::move(Q));
  const std::size_t n = P.size(), m = Q.size();
  std::vector<Vec> out;
  out.reserve(n + m);
  std::size_t i = 0, j = 0;
  while (i < n || j < m) {
    out.push_back(P[i % n] + Q[j % m]);
    const Vec ep = P[(i + 1) % n] - P[i % n], eq = Q[(j + 1) % m] - Q[j % m];
    const double c = cross(ep, eq);
    if (j >= m || (i < n && c > 0)) ++i;
    else if (i >= n || c < 0) ++j;
    else { ++i; ++j; }
  }
  return out;
}

struct Depth {
  double depth;  // > 0: overlap; < 0: separated (not the gap, only its sign)
  Vec normal;    // from A to B
};

// A and B (centred at c) overlap iff c lies inside S = A - B0 (B0: B centred at the origin);
// the depth is the distance from c to the closest edge of S, and B separates along that
// edge's outward normal
Depth brute_depth(const std::vector<Vec>& S, const Vec& c) {
  Depth d{INFINITY, Vec::Zero()};
  for (std::size_t k = 0; k < S.size(); ++k) {
    const Vec e = S[(k + 1) % S.size()] - S[k];
    if (e.norm() == 0.0) continue;
    const Vec out_normal = Vec(e.y(), -e.x()).normalized();
    const double dist = out_normal.dot(S[k] - c);
    if (dist < d.depth) d = {dist, out_normal};
  }
  return d;
}

std::vector<Vec> minkowski_difference(const OvalShape& sa, double ta, const OvalShape& sb, double tb) {
  const auto A = world_polygon(sa, 0, 0, ta);
  auto B = world_polygon(sb, 0, 0, tb);
  for (auto& v : B) v = -v;
  return minkowski(A, B);
}

struct Trial {
  OvalShape sa, sb;
  double ta, tb;
  Vec c;  // centre of B
};

template <bool Exhaustive = false>
ContactGeometry engine_contact(const Trial& t) {
  return oval_contact<Exhaustive>(grain_geometry(t.sa), std::cos(t.ta), std::sin(t.ta), grain_geometry(t.sb),
                      std::cos(t.tb), std::sin(t.tb), t.c.x(), t.c.y());
}

// B along direction dir from A, where the two first touch (found by bisection on the contact
// function), then moved in by `overlap` (negative: a gap)
void place_at_overlap(Trial& t, double dir, double overlap) {
  const Vec u(std::cos(dir), std::sin(dir));
  double lo = 0.0, hi = t.sa.a + t.sb.a;
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (lo + hi);
    t.c = mid * u;
    (engine_contact(t).overlap > 0 ? lo : hi) = mid;
  }
  t.c = (lo - overlap) * u;
}

// random shapes and orientations, B placed along a random direction at a chosen overlap
// (negative: a gap), located by bisection on the contact function
Trial random_trial(Random& rng, double ar_lo, double ar_hi, bool allow_gap) {
  const auto shape = [&] {
    const double a = rng.uniform(1.0, 3.0);
    const double ar = rng.uniform() < 0.15 && ar_lo == 1.0 ? 1.0 : rng.uniform(ar_lo, ar_hi);
    const double b = a / ar;
    const double r = rng.uniform() < 0.5 ? 0.0 : rng.uniform(0.3, 0.95) * b;
    return OvalShape::make(a, b, r);
  };
  Trial t{shape(), shape(), rng.uniform(0, 2 * M_PI), rng.uniform(0, 2 * M_PI), Vec::Zero()};
  const double bmin = std::min(t.sa.b, t.sb.b);
  const double dir = rng.uniform(0, 2 * M_PI);
  const double want = allow_gap && rng.uniform() < 0.2 ? -rng.uniform(1e-3, 0.05) * bmin
                                                       : std::pow(10.0, rng.uniform(-4, -1)) * bmin;
  place_at_overlap(t, dir, want);
  return t;
}

// how far the polygon of oval_polygon(s, 3000) lies inside the oval at most: its vertices are
// on the arcs, so an edge's sagitta R (1 - cos(dt / 2)) <= R dt^2 / 8
double polygon_sagitta(const OvalShape& s) {
  double worst = 0;
  const auto arcs = s.arcs();
  const double al = s.alpha;
  for (int k = 0; k < (s.disk ? 1 : 4); ++k) {
    const double span = s.disk ? 2 * M_PI : (k % 2 == 0 ? 2 * al : M_PI - 2 * al);
    const double dt = span / std::max(8, static_cast<int>(3000 * span));
    worst = std::max(worst, arcs[k].radius * dt * dt / 8);
  }
  return worst;
}

// checks one trial against the brute force; returns whether it overlapped
bool check_against_brute_force(const Trial& t, int id) {
  const Depth truth = brute_depth(minkowski_difference(t.sa, t.ta, t.sb, t.tb), t.c);
  const ContactGeometry g = engine_contact(t);
  if (truth.depth > 0) {
    // the polygons lie inside the ovals, so their Minkowski difference lies inside the true one
    // by at most the two sagittas: the true depth is between the polygons' depth and that plus
    // both sagittas (~1e-7 of the size, where an absolute 2e-6 a once allowed 18 % on the
    // smallest overlaps)
    const double slack = polygon_sagitta(t.sa) + polygon_sagitta(t.sb) + 1e-12 * std::max(t.sa.a, t.sb.a);
    EXPECT_GE(g.overlap, truth.depth - 1e-12 * std::max(t.sa.a, t.sb.a)) << "trial " << id;
    EXPECT_LE(g.overlap, truth.depth + slack) << "trial " << id << " (slack " << slack << ")";
    const double cosang = std::clamp(g.nx * truth.normal.x() + g.ny * truth.normal.y(), -1.0, 1.0);
    EXPECT_LT(std::acos(cosang), 3e-3) << "trial " << id;
    return true;
  }
  EXPECT_LE(g.overlap, 0.0) << "trial " << id << ": separated grains reported touching";
  return false;
}

TEST(ContactGeometry, MatchesBruteForcePenetrationDepth) {
  Random rng(2024);
  int overlapping = 0, separated = 0;
  for (int trial = 0; trial < 1000; ++trial) {
    const Trial t = random_trial(rng, 1.0, 3.0, true);
    (check_against_brute_force(t, trial) ? overlapping : separated)++;
  }
  EXPECT_GE(overlapping, 700);
  EXPECT_GE(separated, 100);
}

TEST(ContactGeometry, TwoKeptArcPairsTakeTheSmallestOverlap) {
  // elongated grains at oblique incidence: the angle test keeps two arc pairs, and only the
  // smallest overlap is the contact (the first or the largest would be wrong)
  Random rng(99);
  int found = 0;
  for (int attempt = 0; attempt < 200000 && found < 60; ++attempt) {
    const Trial t = random_trial(rng, 2.2, 3.0, false);
    if (engine_contact<true>(t).kept_pairs < 2) continue;
    ++found;
    EXPECT_TRUE(check_against_brute_force(t, attempt));
  }
  EXPECT_EQ(found, 60);
}

TEST(ContactGeometry, EarlyExitAgreesWithTheExhaustiveScan) {
  // the rolling-disk early exit returns the same contact as scanning every arc pair, for
  // shallow, deep and separated configurations
  Random rng(7);
  for (int k = 0; k < 20000; ++k) {
    const auto shape = [&] {
      const double a = rng.uniform(1.0, 3.0), ar = rng.uniform(1.0, 3.0);
      return OvalShape::make(a, a / ar, rng.uniform() < 0.5 ? 0.0 : rng.uniform(0.2, 0.95) * a / ar);
    };
    const OvalShape sa = shape(), sb = shape();
    const double ta = rng.uniform(0, 2 * M_PI), tb = rng.uniform(0, 2 * M_PI), dir = rng.uniform(0, 2 * M_PI);
    const double dist = rng.uniform(0.2, 1.0) * (sa.a + sb.a);
    const Trial t{sa, sb, ta, tb, Vec(dist * std::cos(dir), dist * std::sin(dir))};
    const ContactGeometry fast = engine_contact(t), full = engine_contact<true>(t);
    ASSERT_EQ(fast.overlap > 0, full.overlap > 0) << k;
    if (full.overlap > 0) {
      ASSERT_DOUBLE_EQ(fast.overlap, full.overlap) << k;
      ASSERT_DOUBLE_EQ(fast.nx, full.nx) << k;
      ASSERT_DOUBLE_EQ(fast.ny, full.ny) << k;
    }
  }
}

TEST(ContactGeometry, SmallestOverlapPairIsTheContact) {
  // two long ovals crossed in a T: the end of B against the side of A. The end arc of B
  // also passes the angle test against A's far end arc with a larger "overlap"
  const OvalShape s = OvalShape::make(3.0, 1.0);
  const double gap = 1e-3;
  const ContactGeometry g = oval_contact(grain_geometry(s), 1, 0, grain_geometry(s), 0, 1,
                                         0.0, 1.0 + 3.0 - gap);
  EXPECT_NEAR(g.overlap, gap, 1e-12);
  EXPECT_NEAR(g.nx, 0.0, 1e-12);
  EXPECT_NEAR(g.ny, 1.0, 1e-12);
  // contact point midway between the surfaces, on the line x = 0
  EXPECT_NEAR(g.cx, 0.0, 1e-12);
  EXPECT_NEAR(g.cy, 1.0 - 0.5 * gap, 1e-12);
}

TEST(ContactGeometry, DiskPairIsCircleOverlap) {
  const OvalShape d = OvalShape::make(1.0, 1.0);
  const ContactGeometry g = oval_contact(grain_geometry(d), 1, 0, grain_geometry(d), 1, 0, 1.2, 1.6);
  EXPECT_NEAR(g.overlap, 2.0 - 2.0, 1e-12);
  const ContactGeometry h = oval_contact(grain_geometry(d), 1, 0, grain_geometry(d), 1, 0, 1.5, 0.0);
  EXPECT_NEAR(h.overlap, 0.5, 1e-12);
  EXPECT_NEAR(h.cx, 0.75, 1e-12);
}

}  // namespace
}  // namespace ovallab

namespace ovallab {
namespace {

// The extremes of the stability table: AR 4-5 and pointed ends (r = 0.05 b), against the same
// brute force, overlaps up to a tenth of the end radius (the guard stops runs at a half)
TEST(ContactGeometry, ExtremeShapesMatchBruteForce) {
  Random rng(77);
  int overlapping = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const auto shape = [&] {
      const double a = rng.uniform(1.0, 3.0), ar = rng.uniform(4.0, 5.0), b = a / ar;
      return OvalShape::make(a, b, rng.uniform() < 0.5 ? 0.0 : 0.05 * b);
    };
    Trial t{shape(), shape(), rng.uniform(0, 2 * M_PI), rng.uniform(0, 2 * M_PI), Vec::Zero()};
    const double rmin = std::min(t.sa.end_radius, t.sb.end_radius);
    const double dir = rng.uniform(0, 2 * M_PI);
    place_at_overlap(t, dir, std::pow(10.0, rng.uniform(-3, -1)) * rmin);
    overlapping += check_against_brute_force(t, trial) ? 1 : 0;
  }
  EXPECT_GE(overlapping, 250);
}

}  // namespace
}  // namespace ovallab
