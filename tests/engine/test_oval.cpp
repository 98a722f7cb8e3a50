// Oval geometry: area and polar moment against a fine polygon.
#include <gtest/gtest.h>

#include "helpers.h"
#include "ovallab/engine/error.h"
#include "ovallab/engine/oval.h"

namespace ovallab {
namespace {

struct PolygonMoments {
  double area = 0, polar = 0;
};

PolygonMoments polygon_moments(const std::vector<Eigen::Vector2d>& p) {
  PolygonMoments m;
  for (std::size_t k = 0; k < p.size(); ++k) {
    const auto& u = p[k];
    const auto& v = p[(k + 1) % p.size()];
    const double cross = u.x() * v.y() - v.x() * u.y();
    m.area += 0.5 * cross;
    m.polar += cross * (u.x() * u.x() + u.x() * v.x() + v.x() * v.x() + u.y() * u.y() +
                        u.y() * v.y() + v.y() * v.y()) / 12.0;
  }
  return m;
}

TEST(Oval, AreaAndPolarMomentMatchFinePolygon) {
  for (double ar : {1.0, 1.25, 1.43, 1.67, 3.0}) {
    for (double r_over_b : {0.0, 0.2, 0.5, 0.9}) {
      if (ar == 1.0 && r_over_b > 0.0) continue;  // a disk has one radius
      const double a = 2e-3, b = a / ar;
      const OvalShape s = OvalShape::make(a, b, r_over_b * b);
      const PolygonMoments m = polygon_moments(test::oval_polygon(s, 40000));
      EXPECT_NEAR(s.area() / m.area - 1.0, 0.0, 1e-6) << "AR " << ar << " r/b " << r_over_b;
      EXPECT_NEAR(s.polar_moment() / m.polar - 1.0, 0.0, 1e-6) << "AR " << ar << " r/b " << r_over_b;
    }
  }
}

TEST(Oval, ArcsJoinWithoutKink) {
  const OvalShape s = OvalShape::make(2.0, 1.2, 0.5);
  const auto arcs = s.arcs();
  // the junction point is the same seen from the end arc and from the side arc
  const double ex = arcs[0].cx + s.end_radius * std::cos(s.alpha);
  const double ey = arcs[0].cy + s.end_radius * std::sin(s.alpha);
  const double sx = arcs[1].cx + s.side_radius * std::cos(s.alpha);
  const double sy = arcs[1].cy + s.side_radius * std::sin(s.alpha);
  EXPECT_NEAR(ex, sx, 1e-12);
  EXPECT_NEAR(ey, sy, 1e-12);
  // and the extreme points are (a, 0) and (0, b)
  EXPECT_NEAR(arcs[0].cx + s.end_radius, 2.0, 1e-12);
  EXPECT_NEAR(arcs[1].cy + s.side_radius, 1.2, 1e-12);
}

TEST(Oval, DiskTakesTheFastPath) {
  const OvalShape s = OvalShape::make(1.0, 1.0);
  EXPECT_TRUE(s.disk);
  EXPECT_DOUBLE_EQ(s.area(), M_PI);
  EXPECT_DOUBLE_EQ(s.polar_moment(), 0.5 * M_PI);
  EXPECT_FALSE(OvalShape::make(1.25, 1.0).disk);
}

TEST(Oval, DefaultEndRadiusIsEllipseCurvature) {
  const OvalShape s = OvalShape::make(1.43, 1.0);
  EXPECT_DOUBLE_EQ(s.end_radius, 1.0 / 1.43);
}

TEST(Oval, ImpossibleShapesAreRefused) {
  EXPECT_THROW(OvalShape::make(1.0, 2.0), Error);        // b > a
  EXPECT_THROW(OvalShape::make(2.0, 1.0, 1.0), Error);   // r = b
  EXPECT_THROW(OvalShape::make(2.0, 1.0, 1.5), Error);   // r > b
  EXPECT_THROW(OvalShape::make(-1.0, 1.0), Error);
  try {
    OvalShape::make(1.0, 2.0);
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("aspect ratio"), std::string::npos);
  }
}

}  // namespace
}  // namespace ovallab
