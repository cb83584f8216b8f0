#include "sonar/core/geometry.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace sonar::core {
namespace {

OrientedBox makeBox(double cx, double cy, double hx, double hy, double yaw) {
  OrientedBox b;
  b.center = {cx, cy, 0.5};
  b.half_size = {hx, hy, 0.5};
  b.yaw_rad = yaw;
  return b;
}

TEST(OrientedBox, FootprintDistanceMatchesAnalytic) {
  const OrientedBox b = makeBox(1.0, 2.0, 0.5, 0.25, 0.0);
  EXPECT_DOUBLE_EQ(b.footprintDistance({1.0, 2.0}), 0.0);
  EXPECT_NEAR(b.footprintDistance({2.0, 2.0}), 0.5, 1e-12);
  EXPECT_NEAR(b.footprintDistance({2.5, 3.25}), std::hypot(1.0, 1.0), 1e-12);
  // Rotated by 90°: the long axis now runs along y.
  const OrientedBox r = makeBox(0.0, 0.0, 0.5, 0.25, M_PI / 2);
  EXPECT_NEAR(r.footprintDistance({0.0, 1.0}), 0.5, 1e-12);
  EXPECT_NEAR(r.footprintDistance({1.0, 0.0}), 0.75, 1e-12);
}

TEST(OrientedBox, SegmentEntry) {
  const OrientedBox b = makeBox(0.0, 0.0, 1.0, 1.0, 0.3);
  const auto t = b.segmentEntry({-5.0, 0.0, 0.5}, {5.0, 0.0, 0.5});
  ASSERT_TRUE(t.has_value());
  // Entry where x hits the rotated box's face: distance along x from -5 to the face.
  const double face_x = -1.0 / std::cos(0.3);
  EXPECT_NEAR(*t, (face_x + 5.0) / 10.0, 1e-9);
  EXPECT_FALSE(b.segmentEntry({-5.0, 3.0, 0.5}, {5.0, 3.0, 0.5}).has_value());
  EXPECT_FALSE(b.segmentEntry({0.0, 0.0, 2.0}, {0.0, 0.0, 3.0}).has_value());  // above
}

TEST(OrientedBox, OverlapRespectsRotationAndMargin) {
  const OrientedBox a = makeBox(0.0, 0.0, 1.0, 0.1, 0.0);
  const OrientedBox b = makeBox(1.2, 0.0, 0.1, 1.0, 0.0);
  EXPECT_FALSE(footprintsOverlap(a, b));
  EXPECT_TRUE(footprintsOverlap(a, b, 0.15));
  const OrientedBox c = makeBox(0.0, 0.6, 1.0, 0.1, M_PI / 4);  // diagonal crosses a
  EXPECT_TRUE(footprintsOverlap(a, c));
  OrientedBox high = a;
  high.center.z() = 3.0;
  EXPECT_FALSE(boxesOverlap(a, high));
}

TEST(Polygon, AreaAndContainment) {
  const std::vector<Eigen::Vector2d> l = {{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};
  EXPECT_DOUBLE_EQ(polygonArea(l), 3.0);
  EXPECT_TRUE(pointInPolygon(l, {0.5, 1.5}));
  EXPECT_FALSE(pointInPolygon(l, {1.5, 1.5}));
  EXPECT_NEAR(pointSegmentDistance({0.5, 1.0}, {0, 0}, {1, 0}), 1.0, 1e-12);
}

TEST(Angles, WrapIntoHalfOpenInterval) {
  EXPECT_NEAR(wrapAngle(3 * M_PI), M_PI, 1e-12);
  EXPECT_NEAR(wrapAngle(-M_PI), M_PI, 1e-12);
  EXPECT_NEAR(wrapAngle(0.25 + 4 * M_PI), 0.25, 1e-12);
}

}  // namespace
}  // namespace sonar::core
