#include "sonar/sim/renderer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "sonar/core/geometry.hpp"
#include "sonar/core/rng.hpp"
#include "sonar/sim/house_generator.hpp"
#include "sonar/sim/navigability.hpp"
#include "test_worlds.hpp"

namespace sonar::sim {
namespace {

// Analytic planar depth to the inside of the box room [0, w] x [0, h] (walls of thickness t,
// ceiling at the wall height 2.5 m) along the ray d (forward component 1).
double analyticDepth(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double w, double h,
                     double t) {
  double best = std::numeric_limits<double>::infinity();
  auto plane = [&](double coord, double origin, double dir) {
    if (std::abs(dir) < 1e-12) return;
    const double s = (coord - origin) / dir;
    if (s > 0) best = std::min(best, s);
  };
  plane(d.x() > 0 ? w - t / 2 : t / 2, o.x(), d.x());
  plane(d.y() > 0 ? h - t / 2 : t / 2, o.y(), d.y());
  plane(d.z() > 0 ? 2.5 : 0.0, o.z(), d.z());
  return best;
}

Eigen::Vector3d worldRay(const core::CameraIntrinsics& k, int row, int col, double yaw) {
  const Eigen::Vector3d r = k.ray(row, col);
  const Eigen::Vector3d forward(std::cos(yaw), std::sin(yaw), 0),
      right(std::sin(yaw), -std::cos(yaw), 0);
  return forward + r.x() * right - r.y() * Eigen::Vector3d::UnitZ();
}

TEST(Renderer, IntrinsicsFollowFromHfov) {
  const auto k = core::CameraIntrinsics::fromHfov(640, 480, 79.0);
  EXPECT_NEAR(k.fx, 320.0 / std::tan(39.5 * M_PI / 180.0), 1e-9);
  EXPECT_DOUBLE_EQ(k.fx, k.fy);
  EXPECT_NEAR(k.vfovRad() * 180 / M_PI, 63.453, 0.001);  // 2 atan(tan(39.5°) · 3/4)
}

// Every pixel's depth in the box room against the analytic one, at four poses.
void expectBoxRoomDepthExact(const RendererConfig& config) {
  const double w = 6.0, h = 4.5, t = 0.1;
  const Scene room = test::boxRoom(w, h, t);
  const Renderer renderer(room, config);
  const auto& k = renderer.intrinsics();
  for (const auto& [x, y, yaw] : std::vector<std::tuple<double, double, double>>{
           {3.0, 2.2, 0.3}, {1.0, 1.0, 2.5}, {5.2, 3.9, -2.0}, {0.6, 3.0, -0.7}}) {
    core::Pose2 pose;
    pose.position_m = {x, y};
    pose.yaw_rad = yaw;
    const RenderedFrame f = renderer.render(pose);
    const Eigen::Vector3d o(x, y, 0.88);
    double worst = 0.0;
    for (int r = 0; r < k.height; ++r) {
      for (int c = 0; c < k.width; ++c) {
        const double expected =
            std::clamp(analyticDepth(o, worldRay(k, r, c, yaw), w, h, t), 0.5, 5.0);
        worst = std::max(worst, std::abs(f.depth.at(r, c) - expected));
        ASSERT_EQ(f.ground_truth.object_id.at(r, c), -1);
        ASSERT_EQ(f.ground_truth.room_id.at(r, c), 0);
      }
    }
    EXPECT_LT(worst, 1e-3) << "pose " << x << " " << y << " " << yaw;
  }
}

TEST(Renderer, BoxRoomDepthIsExactToAMillimetre) { expectBoxRoomDepthExact({}); }

// Rows are traced in packets of 16 pixels: at widths that are not a multiple of 16 the last
// packet is part outside the image, and its pixels inside must still be traced and written.
TEST(Renderer, ImageWidthsOffThePacketWidthAreTracedToTheLastColumn) {
  for (const int width : {100, 24, 9}) {
    RendererConfig config;
    config.camera.width_px = width;
    config.camera.height_px = 3 * width / 4;
    SCOPED_TRACE(width);
    expectBoxRoomDepthExact(config);
  }
}

TEST(Renderer, BoxObjectAppearsAtPredictedPixels) {
  Scene room = test::boxRoom(8.0, 8.0);
  room.objects.push_back(test::boxObject(7, "cabinet", {4.5, 3.6, 0.45}, {0.6, 1.2, 0.9}, 0.4));
  const Renderer renderer(room, {});
  const auto& k = renderer.intrinsics();
  core::Pose2 pose;
  pose.position_m = {2.0, 3.0};
  pose.yaw_rad = 0.1;
  const RenderedFrame f = renderer.render(pose);
  const core::OrientedBox box = room.objects[0].envelope();
  const Eigen::Vector3d o(2.0, 3.0, 0.88);
  int inter = 0, uni = 0;
  for (int r = 0; r < k.height; ++r) {
    for (int c = 0; c < k.width; ++c) {
      // Analytic projection: the pixel's ray meets the box (nothing else stands in front).
      const bool predicted =
          box.segmentEntry(o, o + 20.0 * worldRay(k, r, c, pose.yaw_rad)).has_value();
      const bool rendered = f.ground_truth.object_id.at(r, c) == 7;
      inter += predicted && rendered;
      uni += predicted || rendered;
    }
  }
  ASSERT_GT(uni, 1000);
  EXPECT_GE(static_cast<double>(inter) / uni, 0.98);
}

TEST(Renderer, ThreadCountDoesNotChangeTheFrame) {
  const Scene house = generateHouse(1, {});
  const Renderer renderer(house, {});
  core::Pose2 pose;
  pose.position_m = {18.4, 8.0};
  pose.yaw_rad = 3.5;
  RenderedFrame one, two;
  renderer.render(pose, one, 1);
  renderer.render(pose, two, 2);
  EXPECT_EQ(one.rgb.data, two.rgb.data);
  EXPECT_EQ(one.depth.data, two.depth.data);
  EXPECT_EQ(one.ground_truth.object_id.data, two.ground_truth.object_id.data);
}

TEST(Renderer, WithoutRgbEveryOtherImageIsTheSame) {
  const Scene house = generateHouse(2, {});
  RendererConfig no_rgb;
  no_rgb.rgb = false;
  const Renderer full(house, {}), depth_only(house, no_rgb);
  core::Rng rng(3);
  for (int i = 0; i < 8; ++i) {
    core::Pose2 pose;
    pose.position_m = {rng.uniform(2.0, 14.0), rng.uniform(2.0, 10.0)};
    pose.yaw_rad = rng.uniform(-M_PI, M_PI);
    RenderedFrame a, b;
    full.render(pose, a, 1);
    depth_only.render(pose, b, 2);
    ASSERT_FALSE(a.rgb.empty());
    EXPECT_TRUE(b.rgb.empty());
    EXPECT_EQ(a.depth.data, b.depth.data);
    EXPECT_EQ(a.ground_truth.object_id.data, b.ground_truth.object_id.data);
    EXPECT_EQ(a.ground_truth.object_label.data, b.ground_truth.object_label.data);
    EXPECT_EQ(a.ground_truth.room_id.data, b.ground_truth.room_id.data);
    EXPECT_EQ(a.ground_truth.room_type.data, b.ground_truth.room_type.data);
  }
}

TEST(Renderer, RoomTypesLookDifferent) {
  // Two identical rooms, one a bathroom (tiles), one a bedroom (planks): mean floor colours
  // differ clearly, and the tiles show a pattern (grout lines).
  auto mean_floor = [](RoomType type, double* spread) {
    Scene s = test::boxRoom(5.0, 5.0);
    s.rooms[0].type = type;
    const Renderer renderer(s, {});
    core::Pose2 pose;
    pose.position_m = {2.5, 1.0};
    pose.yaw_rad = M_PI / 2;
    const RenderedFrame f = renderer.render(pose);
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    double lo = 255, hi = 0;
    const int r = f.rgb.height - 10;
    for (int c = 0; c < f.rgb.width; ++c) {
      for (int k = 0; k < 3; ++k) sum[k] += f.rgb.at(r, c, k);
      lo = std::min<double>(lo, f.rgb.at(r, c, 1));
      hi = std::max<double>(hi, f.rgb.at(r, c, 1));
    }
    *spread = hi - lo;
    return Eigen::Vector3d(sum / f.rgb.width);
  };
  double tiles_spread = 0, planks_spread = 0;
  const Eigen::Vector3d bath = mean_floor(RoomType::kBathroom, &tiles_spread);
  const Eigen::Vector3d bed = mean_floor(RoomType::kBedroom, &planks_spread);
  EXPECT_GT((bath - bed).norm(), 40.0);
  EXPECT_GT(tiles_spread, 15.0);
}

}  // namespace
}  // namespace sonar::sim

namespace sonar::sim {
namespace {

TEST(Renderer, GeneratedHousesAreClosedNoRayEscapes) {
  // Every exterior opening holds a window pane or the front door, so from anywhere inside
  // every pixel sees a surface with an id (a miss would read max depth and no ids).
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const Scene house = generateHouse(seed, {});
    const Renderer renderer(house, {});
    const NavGrid grid = buildNavGrid(house, {});
    core::Rng rng(test::testSeed() + seed);
    int frames = 0;
    while (frames < 15) {
      const core::CellIndex cell{rng.uniformInt(0, grid.geometry.rows() - 1),
                                 rng.uniformInt(0, grid.geometry.cols() - 1)};
      if (!grid.inMainComponent(cell)) continue;
      core::Pose2 pose;
      pose.position_m = grid.geometry.position(cell);
      pose.yaw_rad = rng.uniform(-M_PI, M_PI);
      const RenderedFrame f = renderer.render(pose);
      for (std::size_t i = 0; i < f.depth.data.size(); ++i) {
        ASSERT_TRUE(f.ground_truth.object_id.data[i] >= 0 || f.ground_truth.room_id.data[i] >= 0)
            << "seed " << seed << " pixel " << i;
      }
      ++frames;
    }
  }
}

}  // namespace
}  // namespace sonar::sim
