#include "sonar/sim/geodesic.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "sonar/core/rng.hpp"
#include "test_worlds.hpp"

namespace sonar::sim {
namespace {

TEST(Geodesic, EmptyRoomMatchesEuclideanWithinTwoPercent) {
  const Scene room = test::boxRoom(10.0, 8.0);
  const NavGrid grid = buildNavGrid(room, {});
  const auto seed = test::testSeed();
  SCOPED_TRACE("seed " + std::to_string(seed));
  core::Rng rng(seed);
  const double inset = 0.05 + 0.18 + 0.1;
  double worst = 0.0;
  for (int i = 0; i < 40; ++i) {
    const Eigen::Vector2d a(rng.uniform(inset, 10 - inset), rng.uniform(inset, 8 - inset));
    const Eigen::Vector2d b(rng.uniform(inset, 10 - inset), rng.uniform(inset, 8 - inset));
    const double euclid = (a - b).norm();
    if (euclid < 1.0) continue;
    const auto geo = geodesicDistance(grid, a, b);
    ASSERT_TRUE(geo.has_value());
    const double rel = std::abs(*geo - euclid) / euclid;
    worst = std::max(worst, rel);
    EXPECT_LT(rel, 0.02) << "a=" << a.transpose() << " b=" << b.transpose();
    // The documented bound of the 32-move solver, plus half a cell of snapping.
    EXPECT_LT(*geo, euclid * 1.0131 + 0.05);
  }
  RecordProperty("worst_relative_error", std::to_string(worst));
}

TEST(Geodesic, AroundLShapedCornerMatchesAnalyticWithinThreePercent) {
  const double t = 0.1, r = 0.18;
  const Scene room = test::lRoom(t);
  const NavGrid grid = buildNavGrid(room, {});
  // The walls' convex corner facing the room; the body's free space is bounded there by a
  // circle of radius r, so the shortest path is tangent + arc + tangent.
  const Eigen::Vector2d q(2.0 - t / 2, 2.0 - t / 2);
  for (const auto& [a, b] : std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>>{
           {{5.0, 1.0}, {1.0, 5.0}}, {{5.5, 0.6}, {0.8, 4.2}}, {{3.0, 1.5}, {1.2, 3.5}}}) {
    const double da = (a - q).norm(), db = (b - q).norm();
    const auto angle = [&](const Eigen::Vector2d& p) {
      return std::atan2(p.y() - q.y(), p.x() - q.x());
    };
    // Angle from QA to QB around the free side (through direction (-1, -1)).
    double sweep = angle(b) - angle(a);
    while (sweep < 0) sweep += 2 * M_PI;
    const double around = 2 * M_PI - sweep;
    const double arc = around - std::acos(r / da) - std::acos(r / db);
    ASSERT_GT(arc, 0.0);
    const double analytic = std::sqrt(da * da - r * r) + std::sqrt(db * db - r * r) + r * arc;
    const auto geo = geodesicDistance(grid, a, b);
    ASSERT_TRUE(geo.has_value());
    EXPECT_NEAR(*geo, analytic, 0.03 * analytic) << "a=" << a.transpose() << " b=" << b.transpose();
    EXPECT_GT(*geo, (a - b).norm() + 0.1);  // the wall really is in the way
  }
}

TEST(Geodesic, SealedRoomIsUnreachableNotANumber) {
  Scene s = test::boxRoom(4.0, 4.0);
  Room second;
  second.id = 1;
  second.type = RoomType::kBedroom;
  second.polygon = {{4, 0}, {8, 0}, {8, 4}, {4, 4}};
  s.rooms.push_back(second);
  auto more = test::wallsAround(second.polygon, 1, 0.1, 10);
  s.walls.insert(s.walls.end(), more.begin(), more.end());
  const NavGrid grid = buildNavGrid(s, {});
  EXPECT_FALSE(geodesicDistance(grid, {2.0, 2.0}, {6.0, 2.0}).has_value());
  EXPECT_TRUE(geodesicDistance(grid, {2.0, 2.0}, {3.0, 3.0}).has_value());
  const GeodesicField field(grid, {{2.0, 2.0}});
  EXPECT_EQ(field.atCell(grid.geometry.index({6.0, 2.0})), GeodesicField::kUnreachable);
  // A door through both coincident walls at x = 4 connects them.
  for (auto& w : s.walls) {
    if (w.start.x() == 4.0 && w.end.x() == 4.0) {
      const bool up = w.end.y() > w.start.y();
      w.openings.push_back({OpeningType::kDoor, up ? 1.5 : 1.6, up ? 2.4 : 2.5, 0.0, 2.05});
    }
  }
  const NavGrid open = buildNavGrid(s, {});
  const auto d = geodesicDistance(open, {2.0, 2.0}, {6.0, 2.0});
  ASSERT_TRUE(d.has_value());
  EXPECT_NEAR(*d, 4.0, 0.08);
}

}  // namespace
}  // namespace sonar::sim
