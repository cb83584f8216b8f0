#include "sonar/mapping/fusion_map_builder.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "../sim/test_worlds.hpp"
#include "sonar/core/categories.hpp"
#include "sonar/core/rng.hpp"
#include "sonar/sim/renderer.hpp"

namespace sonar::mapping {
namespace {

TEST(MapRules, TargetConfidenceTakesHigherElseAverages) {
  std::uint8_t s = 0;
  float c = 0.0f;
  updateTargetCell(s, c, 0.6f);
  EXPECT_EQ(s, 1);
  EXPECT_FLOAT_EQ(c, 0.6f);
  updateTargetCell(s, c, 0.8f);  // higher: take it
  EXPECT_FLOAT_EQ(c, 0.8f);
  updateTargetCell(s, c, 0.8f);  // tie: C >= CMap takes C (unchanged)
  EXPECT_FLOAT_EQ(c, 0.8f);
  updateTargetCell(s, c, 0.4f);  // lower: average
  EXPECT_FLOAT_EQ(c, 0.6f);
  EXPECT_EQ(s, 1);
}

TEST(FusionMap, FrameProjectionIsTheBackProjectionFormulaBitForBit) {
  // The per-frame projection computes the heading's sin/cos and the ray offsets once; every
  // cell and height must equal the textbook formula evaluated per pixel, to the bit, or the
  // maps (and episode results) would change.
  const FusionMapConfig config;
  const FusionMapBuilder b(config);
  const auto k = core::CameraIntrinsics::fromConfig(config.camera);
  const core::GridGeometry& g = b.maps().geometry;
  core::Rng rng(5);
  core::Observation obs;
  obs.depth = core::ImageF32(k.width, k.height, 1, 0.0f);
  for (auto& d : obs.depth.data) d = static_cast<float>(rng.uniform(0.3, 5.2));
  int checked = 0, rejected = 0;
  for (int trial = 0; trial < 20; ++trial) {
    core::Pose2 pose;
    pose.position_m = {rng.uniform(-20.0, 20.0), rng.uniform(-20.0, 20.0)};
    pose.yaw_rad = rng.uniform(-M_PI, M_PI);
    const FrameProjection frame = b.projection(obs, pose);
    for (int i = 0; i < 500; ++i) {
      const int row = rng.uniformInt(0, k.height - 1), col = rng.uniformInt(0, k.width - 1);
      const double d = obs.depth.at(row, col);
      const double xo = (col + 0.5 - k.cx) / k.fx, yo = (row + 0.5 - k.cy) / k.fy;
      const double c = std::cos(pose.yaw_rad), s = std::sin(pose.yaw_rad);
      const Eigen::Vector2d p =
          pose.position_m + d * Eigen::Vector2d(c, s) + d * xo * Eigen::Vector2d(s, -c);
      const core::CellIndex expected = g.index(p);
      const bool usable = d > config.camera.min_depth_m + 1e-4 &&
                          d < config.camera.max_depth_m - 1e-4 && g.contains(expected);
      core::CellIndex cell;
      double height = 0.0;
      ASSERT_EQ(frame.project(obs.depth, row, col, cell, height), usable);
      if (!usable) {
        ++rejected;
        continue;
      }
      ++checked;
      EXPECT_EQ(cell, expected);
      EXPECT_EQ(height, config.camera.height_m - d * yo);
    }
  }
  EXPECT_GT(checked, 5000);
  EXPECT_GT(rejected, 100);
}

TEST(MapRules, MultiObjectLabelAndConfidence) {
  std::int16_t l = kNoLabel;
  float c = 0.0f;
  updateMultiCell(l, c, 3, 0.5f);  // empty cell takes the first detection
  EXPECT_EQ(l, 3);
  EXPECT_FLOAT_EQ(c, 0.5f);
  updateMultiCell(l, c, 7, 0.9f);  // higher, other label: replaced
  EXPECT_EQ(l, 7);
  EXPECT_FLOAT_EQ(c, 0.9f);
  updateMultiCell(l, c, 7, 0.5f);  // lower, same label: averaged
  EXPECT_EQ(l, 7);
  EXPECT_FLOAT_EQ(c, 0.7f);
  updateMultiCell(l, c, 2, 0.3f);  // lower, other label: left alone
  EXPECT_EQ(l, 7);
  EXPECT_FLOAT_EQ(c, 0.7f);
  updateMultiCell(l, c, 2, 0.7f);  // tie, other label: label unchanged (C > CMap is false)
  EXPECT_EQ(l, 7);
  EXPECT_FLOAT_EQ(c, 0.7f);
}

TEST(MapRules, ValueUpdate) {
  EXPECT_FLOAT_EQ(updateValueCell(0.0f, 0.8f), 0.8f);  // from 0 the first score is taken
  EXPECT_FLOAT_EQ(updateValueCell(0.0f, 0.0f), 0.0f);
  EXPECT_FLOAT_EQ(updateValueCell(0.5f, 0.5f), 0.5f);
  EXPECT_FLOAT_EQ(updateValueCell(0.2f, 0.8f), (0.04f + 0.64f) / 1.0f);
  EXPECT_FLOAT_EQ(updateValueCell(0.8f, 0.2f),
                  (0.64f + 0.04f) / 1.0f);  // symmetric: leans to the larger
}

TEST(ValueMap, RaysStopAtTheFirstObstacle) {
  FusionMapBuilder b;
  b.reset(0);
  // A wall of obstacle cells 2 m ahead of the agent (map frame x = 2).
  auto& maps = const_cast<FusionMaps&>(b.maps());
  const auto& g = maps.geometry;
  for (double y = -3.0; y <= 3.0; y += 0.025) {
    const auto cell = g.index({2.0, y});
    maps.obstacle(cell.row, cell.col) = 1;
  }
  core::Pose2 pose;  // origin, facing +x
  const int updated = b.updateValue(pose, 0.9);
  EXPECT_GT(updated, 1000);
  EXPECT_NEAR(maps.value(g.index({1.0, 0.0}).row, g.index({1.0, 0.0}).col), 0.9f,
              1e-5);                                                              // on the axis
  EXPECT_EQ(maps.value(g.index({2.5, 0.0}).row, g.index({2.5, 0.0}).col), 0.0f);  // behind the wall
  EXPECT_EQ(maps.value(g.index({-1.0, 0.0}).row, g.index({-1.0, 0.0}).col),
            0.0f);  // behind the agent
  // Off-axis rays carry less: cos^2 of the angle scaled to the half-FOV.
  const double a = 30.0 * M_PI / 180.0, half = 39.5 * M_PI / 180.0;
  const auto off = g.index({1.5 * std::cos(a), 1.5 * std::sin(a)});
  EXPECT_NEAR(maps.value(off.row, off.col), 0.9 * std::pow(std::cos(a / half * M_PI / 2), 2), 0.03);
}

TEST(MapRules, ConfidenceWeightedValueUpdate) {
  float v = 0.0f, c = 0.0f;
  updateValueCellWeighted(v, c, 0.8f, 1.0f);  // the first view is taken whole
  EXPECT_FLOAT_EQ(v, 0.8f);
  EXPECT_FLOAT_EQ(c, 1.0f);
  updateValueCellWeighted(v, c, 0.2f, 1.0f);  // an equal view: the mean
  EXPECT_FLOAT_EQ(v, 0.5f);
  EXPECT_FLOAT_EQ(c, 1.0f);
  updateValueCellWeighted(v, c, 1.0f, 0.25f);  // a view from the edge counts a fifth
  EXPECT_FLOAT_EQ(v, (1.0f * 0.5f + 0.25f * 1.0f) / 1.25f);
  EXPECT_FLOAT_EQ(c, (1.0f + 0.0625f) / 1.25f);
  float v0 = 0.3f, c0 = 0.0f;
  updateValueCellWeighted(v0, c0, 0.9f, 0.0f);  // no weight on either side: unchanged
  EXPECT_FLOAT_EQ(v0, 0.3f);
}

/// Two regions of a constructed map, each seen in `views` frames from the origin with VLM
/// scores of noise sd 0.15: A (2 m ahead, +x) with scores averaging 0.6 but always 30° off the
/// optical axis, B (2 m behind) averaging 0.4 and on the axis. Returns V(A) − V(B).
double regionValueLead(bool confidence_weighted, int views) {
  FusionMapConfig config;
  config.value_confidence_weighted = confidence_weighted;
  FusionMapBuilder b(config);
  b.reset(0);
  const auto& maps = b.maps();
  const auto& g = maps.geometry;
  core::Rng rng(5);
  core::Pose2 a_off_axis, b_on_axis;
  a_off_axis.yaw_rad = -30.0 * M_PI / 180.0;
  b_on_axis.yaw_rad = M_PI;
  auto noisy = [&](double mean) {
    return std::clamp(mean + 0.15 * rng.normal(0.0, 1.0), 0.0, 1.0);
  };
  for (int i = 0; i < views; ++i) {
    b.updateValue(a_off_axis, noisy(0.6));
    b.updateValue(b_on_axis, noisy(0.4));
  }
  const auto a = g.index({2.0, 0.0}), c = g.index({-2.0, 0.0});
  return maps.value(a.row, a.col) - maps.value(c.row, c.col);
}

TEST(ValueMap, ConfidenceWeightedFusionRanksRegionsByScoreNotByViewingAngle) {
  // Averaged, the better region leads by about the difference of the means (0.2), wherever in
  // the view it was; the paper's update stores S times the ray weight (0.13 at 30° of a 39.5°
  // half-FOV), so a region seen only off the axis ranks below a worse one seen straight on.
  const double weighted = regionValueLead(true, 20);
  EXPECT_GT(weighted, 0.12);
  EXPECT_LT(weighted, 0.28);
  EXPECT_LT(regionValueLead(false, 20), -0.2);
}

TEST(Sci, ShareOfViewPixelsOnConfidentLabels) {
  FusionMapConfig config;
  config.camera.width_px = 8;
  config.camera.height_px = 4;
  config.depth_stride_px = 1;
  FusionMapBuilder b(config);
  b.reset(0);
  // Depth 2 m everywhere: every pixel sees a wall 2 m ahead; rows differ only in height.
  core::Observation obs;
  obs.depth = core::ImageF32(8, 4, 1, 2.0f);
  auto& maps = const_cast<FusionMaps&>(b.maps());
  core::Pose2 pose;
  // Label the cells seen by the left half of the image with high confidence, one of them low.
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) {
      const double xo = (c + 0.5 - 4.0) / core::CameraIntrinsics::fromConfig(config.camera).fx;
      const auto cell = maps.geometry.index({2.0, -2.0 * xo});
      maps.multi_label(cell.row, cell.col) = 5;
      maps.multi_confidence(cell.row, cell.col) = c == 0 ? 0.5f : 0.9f;
    }
  }
  // 3 of 8 columns are labelled with confidence > 0.6.
  EXPECT_NEAR(b.computeSci(obs, b.projection(obs, pose)), 3.0 / 8.0, 1e-12);
  obs.depth = core::ImageF32(8, 4, 1, 5.0f);  // beyond range: nothing seen
  EXPECT_EQ(b.computeSci(obs, b.projection(obs, pose)), 0.0);
}

TEST(FusionMap, VlmCheckedCellsKeepTheMeanVlmScoreOfTheirLabel) {
  FusionMapConfig config;
  config.camera.width_px = 8;
  config.camera.height_px = 4;
  config.depth_stride_px = 1;
  // Depth 2 m everywhere: a wall 2 m ahead, and one detection that covers the whole frame.
  core::Observation obs;
  obs.depth = core::ImageF32(8, 4, 1, 2.0f);
  auto detection = [](int label, double confidence) {
    core::Detection d;
    d.label = label;
    d.confidence = confidence;
    d.box = {0, 0, 8, 4};
    d.mask = core::Image<std::uint8_t>(8, 4, 1, 1);
    return d;
  };
  std::vector<double> scores(core::objectLabels().size(), -1.0);
  auto labelled = [](const FusionMaps& m, int label) {
    std::vector<core::CellIndex> cells;
    for (int r = 0; r < m.geometry.rows(); ++r) {
      for (int c = 0; c < m.geometry.cols(); ++c) {
        if (m.multi_label(r, c) == label) cells.push_back({r, c});
      }
    }
    return cells;
  };

  // Off (the default): no VLM layers, and the checked confidence is CMap_multi.
  FusionMapBuilder plain(config);
  plain.reset(0);
  scores[5] = 0.2;
  plain.update(obs, {detection(5, 0.8)}, 0.0, scores);
  EXPECT_EQ(plain.maps().multi_vlm.size(), 0);
  const auto plain_cells = labelled(plain.maps(), 5);
  ASSERT_FALSE(plain_cells.empty());
  for (const auto& c : plain_cells) {
    EXPECT_FLOAT_EQ(plain.maps().checkedMultiConfidence(c.row, c.col),
                    plain.maps().multi_confidence(c.row, c.col));
  }

  config.vlm_checked_semantics = true;
  FusionMapBuilder b(config);
  b.reset(0);
  const auto& m = b.maps();
  b.update(obs, {detection(5, 0.8)}, 0.0, scores);  // the VLM says 0.2 of label 5 ...
  scores[5] = 0.6;
  b.update(obs, {detection(5, 0.7)}, 0.0, scores);  // ... then 0.6
  scores[5] = -1.0;
  b.update(obs, {detection(5, 0.7)}, 0.0, scores);  // not asked: no vote
  const auto cells = labelled(m, 5);
  ASSERT_EQ(cells.size(), plain_cells.size());
  for (const auto& c : cells) {
    EXPECT_EQ(m.multi_vlm_frames(c.row, c.col), 2);
    EXPECT_NEAR(m.multi_vlm(c.row, c.col), 0.4, 1e-6);
    EXPECT_NEAR(m.checkedMultiConfidence(c.row, c.col), m.multi_confidence(c.row, c.col) * 0.4,
                1e-6);
  }
  // With a minimum score the cell reads as unlabelled below it and as CMap_multi above it.
  auto gated = config;
  gated.vlm_check_min_score = 0.5;
  FusionMapBuilder g(gated);
  g.reset(0);
  scores[5] = 0.4;
  g.update(obs, {detection(5, 0.8)}, 0.0, scores);
  scores[3] = 0.6;
  g.update(obs, {detection(3, 0.9)}, 0.0, scores);
  for (const auto& c : cells) {
    EXPECT_FLOAT_EQ(g.maps().checkedMultiConfidence(c.row, c.col), 0.9f);
  }
  scores[1] = 0.45;
  g.update(obs, {detection(1, 0.95)}, 0.0, scores);
  for (const auto& c : cells) {
    EXPECT_FLOAT_EQ(g.maps().multi_confidence(c.row, c.col), 0.95f);
    EXPECT_FLOAT_EQ(g.maps().checkedMultiConfidence(c.row, c.col), 0.0f);
  }
  // A more confident detection of another label takes the cells: the mean starts again.
  scores[7] = 0.9;
  b.update(obs, {detection(7, 0.95)}, 0.0, scores);
  EXPECT_TRUE(labelled(m, 5).empty());
  for (const auto& c : cells) {
    EXPECT_EQ(m.multi_label(c.row, c.col), 7);
    EXPECT_EQ(m.multi_vlm_frames(c.row, c.col), 1);
    EXPECT_NEAR(m.multi_vlm(c.row, c.col), 0.9, 1e-6);
  }
  // A less confident detection of the first label leaves the cells and their mean alone.
  scores[5] = 0.1;
  b.update(obs, {detection(5, 0.5)}, 0.0, scores);
  for (const auto& c : cells) {
    EXPECT_EQ(m.multi_label(c.row, c.col), 7);
    EXPECT_EQ(m.multi_vlm_frames(c.row, c.col), 1);
    EXPECT_NEAR(m.multi_vlm(c.row, c.col), 0.9, 1e-6);
  }
}

TEST(FusionMap, FullTurnInABoxRoomMapsTheWallsAndTheRoom) {
  const double w = 6.0, h = 5.0, t = 0.1;
  const sim::Scene room = sim::test::boxRoom(w, h, t);
  const sim::Renderer renderer(room, {});
  FusionMapBuilder b;
  b.reset(0);
  const Eigen::Vector2d start(3.0, 2.5);
  for (int k = 0; k < 12; ++k) {
    core::Pose2 pose;
    pose.position_m = start;
    pose.yaw_rad = k * M_PI / 6.0;
    const sim::RenderedFrame f = renderer.render(pose);
    core::Observation obs;
    obs.depth = f.depth;
    obs.gps_m = Eigen::Vector2d::Zero();
    obs.compass_rad = pose.yaw_rad;
    obs.step = k;
    b.update(obs, {}, 0.5);
  }
  const auto& maps = b.maps();
  const auto& g = maps.geometry;
  // World position of a cell (map frame = start frame, start yaw 0).
  auto world = [&](int r, int c) { return Eigen::Vector2d(g.position({r, c}) + start); };
  auto wall_dist = [&](const Eigen::Vector2d& p) {
    // Distance to the inner wall faces' band (the wall bodies).
    const double dx = std::min(std::abs(p.x() - 0.0), std::abs(p.x() - w));
    const double dy = std::min(std::abs(p.y() - 0.0), std::abs(p.y() - h));
    return std::min(dx, dy) - t / 2;
  };
  const double res = g.resolution();
  int obstacles = 0, near_wall = 0, face_cells = 0, face_found = 0, interior = 0, explored = 0;
  for (int r = 0; r < g.rows(); ++r) {
    for (int c = 0; c < g.cols(); ++c) {
      const Eigen::Vector2d p = world(r, c);
      const bool inside = p.x() > t / 2 && p.x() < w - t / 2 && p.y() > t / 2 && p.y() < h - t / 2;
      if (maps.obstacle(r, c)) {
        ++obstacles;
        near_wall += wall_dist(p) <= 1.5 * res;  // one-cell tolerance
      }
      // Cells of the inner face band inside the room's outline.
      if (p.x() >= 0 && p.x() <= w && p.y() >= 0 && p.y() <= h &&
          std::abs(wall_dist(p)) <= 0.5 * res) {
        ++face_cells;
        bool found = false;
        for (int dr = -1; dr <= 1 && !found; ++dr) {
          for (int dc = -1; dc <= 1 && !found; ++dc) found = maps.obstacle(r + dr, c + dc);
        }
        face_found += found;
      }
      if (inside && wall_dist(p) > res) {
        ++interior;
        explored += maps.explored(r, c);
      }
    }
  }
  ASSERT_GT(obstacles, 100);
  EXPECT_GE(static_cast<double>(near_wall) / obstacles, 0.95);
  EXPECT_GE(static_cast<double>(face_found) / face_cells, 0.95);
  EXPECT_GE(static_cast<double>(explored) / interior, 0.95);
  // Frontier cells are explored, free and touch the unexplored (here: nothing is left inside).
  for (const auto& f : b.frontiers()) {
    for (const auto& cell : f.cells) {
      ASSERT_TRUE(maps.explored(cell.row, cell.col));
      ASSERT_FALSE(maps.obstacle(cell.row, cell.col));
      bool touches = false;
      for (int dr = -1; dr <= 1; ++dr) {
        for (int dc = -1; dc <= 1; ++dc)
          touches = touches || !maps.explored(cell.row + dr, cell.col + dc);
      }
      ASSERT_TRUE(touches);
    }
  }
}

TEST(FusionMap, FrontiersSplitAndSmallOnesDrop) {
  FusionMapConfig config;
  config.min_frontier_cells = 5;
  FusionMapBuilder b(config);
  b.reset(0);
  auto& maps = const_cast<FusionMaps&>(b.maps());
  const auto& g = maps.geometry;
  const auto c0 = g.index({0.0, 0.0});
  // An explored 20 x 20 block with an obstacle column cutting its right edge in two, plus a
  // 2-cell explored speck elsewhere.
  for (int r = c0.row; r < c0.row + 20; ++r) {
    for (int c = c0.col; c < c0.col + 20; ++c) maps.explored(r, c) = 1;
  }
  for (int c = c0.col; c < c0.col + 20; ++c) maps.obstacle(c0.row + 10, c) = 1;
  maps.explored(c0.row + 50, c0.col + 50) = maps.explored(c0.row + 50, c0.col + 51) = 1;
  b.touchRegion({c0.row - 2, c0.col - 2}, {c0.row + 53, c0.col + 53});
  b.updateFrontiers();
  // The block's border splits at the obstacle row into two frontiers (38 and 36 cells); the
  // 2-cell speck is below the minimum size.
  ASSERT_EQ(b.frontiers().size(), 2u);
  std::vector<std::size_t> sizes = {b.frontiers()[0].cells.size(), b.frontiers()[1].cells.size()};
  std::sort(sizes.begin(), sizes.end());
  EXPECT_EQ(sizes, (std::vector<std::size_t>{36, 38}));
  for (const auto& f : b.frontiers()) {
    EXPECT_TRUE(maps.frontier(f.representative.row, f.representative.col));
  }
}

}  // namespace
}  // namespace sonar::mapping
