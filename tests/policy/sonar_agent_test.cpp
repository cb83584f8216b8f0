#include "sonar/policy/sonar_agent.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <memory>
#include <set>
#include <vector>

#include <gtest/gtest.h>

#include "policy/agent_test_util.hpp"
#include "sim/test_worlds.hpp"
#include "sonar/core/categories.hpp"
#include "sonar/perception/simulated_detector.hpp"
#include "sonar/perception/simulated_vlm.hpp"
#include "sonar/planning/local_planner.hpp"
#include "sonar/policy/navigation_map.hpp"
#include "sonar/prediction/target_prediction_module.hpp"
#include "sonar/sim/house_priors.hpp"
#include "sonar/sim/navigability.hpp"
#include "sonar/sim/simulator.hpp"
#include "sonar/sim/view_points.hpp"

namespace sonar::policy {
namespace {

using test::bathroomWithToilet;
using test::makeAgent;
using test::Outcome;
using test::run;

TEST(SonarAgent, WalksToAVisibleObjectAndStopsAtAViewPoint) {
  const sim::Scene room = bathroomWithToilet();
  core::Pose2 start;
  start.position_m = {1.0, 2.0};
  start.yaw_rad = 0.0;
  auto agent = makeAgent({});
  const Outcome o = run(*agent, room, start, "toilet", 200);
  EXPECT_TRUE(o.stopped);
  EXPECT_LT(o.steps, 80);  // 6 m: ~24 forward steps, the look-around and a few turns
  EXPECT_LE(o.view_point_distance_m, 0.1) << "stopped but not at a view point";
  EXPECT_GE(agent->episodeInfo()["locks"].get<int>(), 1);
  EXPECT_EQ(agent->episodeInfo()["stop_reason"], "target_reached");
}

TEST(SonarAgent, TurnsRoundForAnObjectBehindItAndGoesRoundAnObstacle) {
  sim::Scene room = sim::test::boxRoom(8.0, 5.0);
  room.rooms[0].type = sim::RoomType::kBedroom;
  room.objects.push_back(sim::test::boxObject(1, "bed", {1.2, 2.5, 0.3}, {2.0, 1.6, 0.6}));
  // A wardrobe-sized block between the start and the bed.
  room.objects.push_back(sim::test::boxObject(2, "cabinet", {3.6, 2.5, 0.9}, {0.6, 2.0, 1.8}));
  core::Pose2 start;
  start.position_m = {6.5, 2.5};
  start.yaw_rad = 0.0;  // facing away from the bed
  auto agent = makeAgent({});
  const Outcome o = run(*agent, room, start, "bed", 300);
  EXPECT_TRUE(o.stopped);
  EXPECT_LE(o.view_point_distance_m, 0.1);
}

/// The 8 m x 5 m bathroom cut in two at x = 4 m by two tall cabinets that leave a 0.55 m gap:
/// the body (0.36 m) fits, the 10 cm planning cells and their inflation close it.
sim::Scene bathroomBehindAGap() {
  sim::Scene room = bathroomWithToilet();
  room.objects.push_back(sim::test::boxObject(2, "cabinet", {4.0, 1.1, 1.0}, {0.4, 2.2, 2.0}));
  room.objects.push_back(sim::test::boxObject(3, "cabinet", {4.0, 3.875, 1.0}, {0.4, 2.25, 2.0}));
  return room;
}

/// The toilet episode from `start`, once with the narrow-passage map switched off, once with the
/// default config.
struct NarrowRuns {
  Outcome without, with;
  nlohmann::json without_info, with_info;
};

NarrowRuns withoutAndWithNarrowPassages(const sim::Scene& room, const core::Pose2& start) {
  SonarAgentConfig usual;
  usual.narrow.enabled = false;
  NarrowRuns r;
  auto without = makeAgent(usual);
  r.without = run(*without, room, start, "toilet", 300);
  r.without_info = without->episodeInfo();
  auto with = makeAgent({});
  r.with = run(*with, room, start, "toilet", 300);
  r.with_info = with->episodeInfo();
  return r;
}

TEST(SonarAgent, SqueezesThroughAGapTheUsualPlanningMapCloses) {
  const sim::Scene room = bathroomBehindAGap();
  const sim::NavGrid grid = sim::buildNavGrid(room, {});
  // The simulator lets the body through: both halves are one navigable component.
  ASSERT_TRUE(grid.inMainComponent(grid.geometry.index({1.0, 2.0})));
  ASSERT_TRUE(grid.inMainComponent(grid.geometry.index({6.0, 2.5})));
  // In the gap's mouth the look-around explores all of this half before the toilet beyond is
  // locked on: no frontier is left to reach on the usual map.
  core::Pose2 start;
  start.position_m = {2.5, 2.475};
  const NarrowRuns r = withoutAndWithNarrowPassages(room, start);
  EXPECT_EQ(r.without_info["stop_reason"], "no_frontier");
  EXPECT_GT(r.without.view_point_distance_m, 2.0);
  EXPECT_GE(r.with_info["narrow_passage_step"].get<int>(), 0);
  EXPECT_EQ(r.with_info["narrow_lock_approaches"].get<int>(), 0);
  // The recover phase took the one step that switched the map; without it there is none.
  EXPECT_EQ(r.with_info["phase_steps"]["recover"].get<int>(), 1);
  EXPECT_EQ(r.without_info["phase_steps"]["recover"].get<int>(), 0);
  EXPECT_TRUE(r.with.stopped);
  EXPECT_LE(r.with.view_point_distance_m, 0.1);
}

TEST(SonarAgent, ApproachesALockOnTheNarrowPassageMapWhenTheUsualOneCannotGetNear) {
  // From the far end of this half the toilet beyond the gap is locked on while frontiers of this
  // half are still left: the lock, not a lack of frontiers, is what needs the finer map, and the
  // nearest point of the usual one is over 3 m from the toilet.
  const sim::Scene room = bathroomBehindAGap();
  core::Pose2 start;
  start.position_m = {1.0, 2.0};
  const NarrowRuns r = withoutAndWithNarrowPassages(room, start);
  EXPECT_GE(r.without_info["lock_rejections"].value("no reachable point near the lock", 0), 1);
  EXPECT_GT(r.without.view_point_distance_m, 0.1);
  EXPECT_EQ(r.with_info["narrow_lock_approaches"].get<int>(), 1);
  EXPECT_LT(r.with_info["narrow_passage_step"].get<int>(), 0);     // not for the episode
  EXPECT_EQ(r.with_info["phase_steps"]["recover"].get<int>(), 1);  // the lock's switch
  EXPECT_TRUE(r.with.stopped);
  EXPECT_LE(r.with.view_point_distance_m, 0.1);
}

/// Per frontier choice: the DAR weights it used and those of its frame's SCI.
struct ChoiceWeights {
  double used = 0.0, frame = 0.0;  // w_pred
  double previous = -1.0;          // w_pred of the choice before; -1 for the first
};

std::vector<ChoiceWeights> frontierChoices(const SonarAgentConfig& config, int steps) {
  // A 14 m x 10 m living room with furniture in one corner (SCI varies with the view) and no
  // bed in it: the agent explores for the whole run.
  sim::Scene room = sim::test::boxRoom(14.0, 10.0);
  room.rooms[0].type = sim::RoomType::kLivingRoom;
  room.objects.push_back(sim::test::boxObject(1, "sofa", {2.0, 1.0, 0.4}, {1.8, 0.8, 0.8}));
  room.objects.push_back(sim::test::boxObject(2, "table", {2.0, 2.5, 0.35}, {1.0, 0.6, 0.7}));
  room.objects.push_back(sim::test::boxObject(3, "tv_monitor", {0.3, 2.5, 0.8}, {0.2, 1.0, 0.6}));
  room.objects.push_back(sim::test::boxObject(4, "cabinet", {7.0, 5.0, 1.0}, {2.0, 0.5, 2.0}));
  auto agent = makeAgent(config);
  core::Pose2 start;
  start.position_m = {3.5, 2.0};
  std::vector<ChoiceWeights> out;
  run(*agent, room, start, "bed", steps, 3, [&](int step) {
    const FrontierChoice& c = agent->lastChoice();
    if (c.step == step) {  // a choice was made in this step
      out.push_back({c.weights.w_pred, agent->lastStep().weights.w_pred,
                     out.empty() ? -1.0 : out.back().used});
    }
  });
  return out;
}

TEST(SonarAgent, AnIntervalReChoiceCanKeepTheWeightsItsGoalWasChosenWith) {
  // By default every choice weighs DAR with the SCI of its own frame (paper §3.4 item 3).
  const auto usual = frontierChoices({}, 150);
  ASSERT_GE(usual.size(), 3u);
  for (const ChoiceWeights& c : usual) EXPECT_DOUBLE_EQ(c.used, c.frame);
  // With rechoose_keeps_weights an interval re-choice uses the weights of the goal it replaces.
  SonarAgentConfig keep;
  keep.rechoose_keeps_weights = true;
  const auto kept = frontierChoices(keep, 150);
  ASSERT_GE(kept.size(), 3u);
  int inherited = 0;
  for (const ChoiceWeights& c : kept) {
    EXPECT_TRUE(c.used == c.frame || c.used == c.previous);
    if (c.used == c.previous && c.used != c.frame) ++inherited;
  }
  EXPECT_GE(inherited, 1);
}

/// Frontier choices made at the re-choice interval that kept the previous goal (the chosen
/// cell within blacklist_radius_m of the previous choice's), and all choices at the interval.
std::pair<int, int> intervalChoicesKept(const SonarAgentConfig& config, int steps) {
  // A 30 m x 12 m living room with no bed: the agent explores the whole run, and frontiers at
  // both ends compete.
  sim::Scene room = sim::test::boxRoom(30.0, 12.0);
  room.rooms[0].type = sim::RoomType::kLivingRoom;
  room.objects.push_back(sim::test::boxObject(1, "sofa", {2.0, 1.0, 0.4}, {1.8, 0.8, 0.8}));
  room.objects.push_back(sim::test::boxObject(4, "cabinet", {7.0, 5.0, 1.0}, {2.0, 0.5, 2.0}));
  room.objects.push_back(sim::test::boxObject(5, "cabinet", {15.0, 8.0, 1.0}, {0.5, 4.0, 2.0}));
  room.objects.push_back(sim::test::boxObject(6, "table", {22.0, 4.0, 0.35}, {1.0, 0.6, 0.7}));
  auto agent = makeAgent(config);
  core::Pose2 start;
  start.position_m = {3.5, 2.0};
  int kept = 0, at_interval = 0, previous_step = -1;
  Eigen::Vector2d previous_goal = Eigen::Vector2d::Zero();
  run(*agent, room, start, "bed", steps, 3, [&](int step) {
    const FrontierChoice& c = agent->lastChoice();
    if (c.step != step) return;
    const Eigen::Vector2d goal = *agent->lastStep().goal_m;
    if (previous_step >= 0 && step - previous_step == config.rechoose_interval_steps) {
      ++at_interval;
      kept += (goal - previous_goal).norm() <= config.blacklist_radius_m ? 1 : 0;
    }
    previous_step = step;
    previous_goal = goal;
  });
  return {kept, at_interval};
}

TEST(SonarAgent, TheReChoiceMarginKeepsTheCurrentGoalAtTheInterval) {
  // The paper's DAR (no travel cost, which itself favours the goal being approached).
  SonarAgentConfig paper;
  paper.dar.travel_cost_per_m = 0.0;
  const auto [kept_plain, plain] = intervalChoicesKept(paper, 200);
  SonarAgentConfig sticky = paper;
  sticky.rechoose_margin = 1e6;  // nothing outscores the current goal's cells by this
  const auto [kept_sticky, sticky_choices] = intervalChoicesKept(sticky, 200);
  ASSERT_GE(plain, 2);
  ASSERT_GE(sticky_choices, 2);
  EXPECT_LT(kept_plain, plain);  // the plain arg max moves the goal at some interval
  // With the margin the goal moves at an interval only where it is done at the same step
  // (reached or stale) or its cells are no longer candidates; it is kept more often.
  EXPECT_GT(kept_sticky, kept_plain);
  // The default travel cost keeps the goal being approached more often than the paper's DAR:
  // a far frontier must outscore it by 0.2 per metre of extra path.
  const auto [kept_default, default_choices] = intervalChoicesKept({}, 200);
  ASSERT_GE(default_choices, 2);
  EXPECT_GT(kept_default, kept_plain);
}

TEST(SonarAgent, TheDarWeightsFollowTheMeanSciOfTheLastFrames) {
  const sim::Scene room = bathroomWithToilet();
  core::Pose2 start;
  start.position_m = {1.0, 2.0};
  for (const int window : {1, 5}) {
    SonarAgentConfig config;
    config.sci_window_steps = window;
    auto agent = makeAgent(config);
    std::vector<double> sci;
    int differs = 0;  // steps whose weights are not their own frame's SCI
    run(*agent, room, start, "toilet", 40, 7, [&](int) {
      const StepTrace& t = agent->lastStep();
      sci.push_back(t.map.sci);
      const std::size_t n = std::min<std::size_t>(sci.size(), window);
      double mean = 0.0;
      for (std::size_t i = sci.size() - n; i < sci.size(); ++i) mean += sci[i];
      mean /= static_cast<double>(n);
      EXPECT_NEAR(t.weights.w_vlm, mean, 1e-9) << "step " << sci.size() - 1;
      EXPECT_NEAR(t.weights.w_pred, 1.0 - mean, 1e-9);
      differs += std::abs(t.weights.w_vlm - t.map.sci) > 1e-6 ? 1 : 0;
    });
    ASSERT_GE(sci.size(), 10u);
    if (window == 1) {
      EXPECT_EQ(differs, 0);
    } else {
      EXPECT_GT(differs, 0);  // the frames' SCI changes as the agent turns
    }
  }
}

TEST(SonarAgent, IdenticalSeedsGiveIdenticalEpisodes) {
  const sim::Scene room = bathroomWithToilet();
  core::Pose2 start;
  start.position_m = {1.0, 2.0};
  auto a = makeAgent({});
  auto b = makeAgent({});
  const Outcome x = run(*a, room, start, "toilet", 120);
  const Outcome y = run(*b, room, start, "toilet", 120);
  EXPECT_EQ(x.steps, y.steps);
  EXPECT_DOUBLE_EQ(x.view_point_distance_m, y.view_point_distance_m);
  EXPECT_EQ(a->episodeInfo(), b->episodeInfo());
}

TEST(SonarAgent, DisablingVmNeverAsksTheVlmAndKeepsTheValueMapEmpty) {
  const sim::Scene room = bathroomWithToilet();
  SonarAgentConfig config;
  config.components.vm = false;
  auto agent = makeAgent(config);
  core::Pose2 start;
  start.position_m = {1.0, 2.0};
  run(*agent, room, start, "toilet", 30);
  EXPECT_EQ(agent->mapBuilder().maps().value.maxCoeff(), 0.0f);
  EXPECT_DOUBLE_EQ(agent->lastStep().weights.w_pred, 1.0);
  auto full = makeAgent({});
  run(*full, room, start, "toilet", 30);
  EXPECT_GT(full->mapBuilder().maps().value.maxCoeff(), 0.0f);
}

/// A VLM service that times out on odd steps (degraded mode) and is the simulated VLM otherwise.
class FlakyVlm : public perception::VlmScorer {
 public:
  FlakyVlm()
      : inner_(perception::RelatednessTable::fromLabelGivenRoom(
            sim::labelGivenRoomType(sim::defaultHousePriors()))) {}
  void reset(std::uint64_t seed) override { inner_.reset(seed); }
  perception::VlmResult score(const core::Observation& obs, int target) override {
    if (obs.step % 2 == 0) return inner_.score(obs, target);
    perception::VlmResult r;
    r.status = core::PerceptionStatus::kTimeout;
    return r;
  }
  std::string name() const override { return "flaky"; }

 private:
  perception::SimulatedVlm inner_;
};

TEST(SonarAgent, AFailedVlmCallLeavesDarToTheTpmForThatStep) {
  const sim::Scene room = bathroomWithToilet();
  SonarAgent agent(
      {}, std::make_unique<perception::SimulatedDetector>(perception::detectorPreset("default")),
      std::make_unique<FlakyVlm>(),
      std::make_shared<prediction::TargetPredictor>(
          std::string(SONAR_SOURCE_DIR) + "/models/tpm/tpm.pt", 1));
  sim::Simulator sim({});
  core::Pose2 start;
  start.position_m = {1.0, 2.0};
  const int goal = *core::labelId("toilet");
  const core::Observation* obs = &sim.reset(std::make_shared<const sim::Scene>(room), start, goal);
  agent.reset(goal, 7);
  int failed = 0, trusted_vlm = 0;
  for (int step = 0; step < 30; ++step) {
    const core::Action a = agent.act(*obs);
    const StepTrace& t = agent.lastStep();
    if (obs->step % 2 == 1) {
      ++failed;
      EXPECT_DOUBLE_EQ(t.weights.w_pred, 1.0) << "step " << obs->step;
      EXPECT_DOUBLE_EQ(t.weights.w_vlm, 0.0) << "step " << obs->step;
    } else {
      const DarWeights w = darWeights(t.map.sci, Components{});
      EXPECT_DOUBLE_EQ(t.weights.w_vlm, w.w_vlm) << "step " << obs->step;
      trusted_vlm += t.weights.w_vlm > 0.0;
    }
    if (a == core::Action::kStop) break;
    obs = &sim.step(a);
  }
  EXPECT_GT(trusted_vlm, 0);  // the steps with a score do weigh the VLM
  EXPECT_EQ(agent.episodeInfo()["perception_failures"], failed);
}

/// The default simulated VLM, recording every question (step, label).
class CountingVlm : public perception::VlmScorer {
 public:
  explicit CountingVlm(std::vector<std::pair<int, int>>* asked)
      : inner_(test::defaultVlm()), asked_(asked) {}
  void reset(std::uint64_t seed) override { inner_->reset(seed); }
  perception::VlmResult score(const core::Observation& obs, int label) override {
    asked_->emplace_back(obs.step, label);
    return inner_->score(obs, label);
  }
  std::string name() const override { return "counting"; }

 private:
  std::unique_ptr<perception::VlmScorer> inner_;
  std::vector<std::pair<int, int>>* asked_;
};

TEST(SonarAgent, VlmCheckedSemanticsAskTheVlmOncePerDetectedLabelAndWeighTheTpmInput) {
  const sim::Scene room = bathroomWithToilet();
  const int toilet = *core::labelId("toilet");
  core::Pose2 start;
  start.position_m = {1.0, 2.0};
  for (const bool checked : {false, true}) {
    SCOPED_TRACE(checked ? "vlm_checked_semantics" : "default");
    SonarAgentConfig config;
    config.map.vlm_checked_semantics = checked;
    std::vector<std::pair<int, int>> asked;
    SonarAgent agent(
        config,
        std::make_unique<perception::SimulatedDetector>(perception::detectorPreset("default")),
        std::make_unique<CountingVlm>(&asked), test::committedTpm());
    int other_labels = 0;
    run(agent, room, start, "toilet", 30, 7, [&](int step) {
      std::set<int> expected = {toilet};  // the value map's question
      for (const core::Detection& d : agent.lastDetections().detections) {
        if (checked) expected.insert(d.label);
      }
      std::vector<int> got;
      for (const auto& [s, label] : asked) {
        if (s == step) got.push_back(label);
      }
      // Each label once: the target's score is the value map's, not asked again.
      EXPECT_EQ(got.size(), expected.size()) << "step " << step;
      EXPECT_EQ(std::set<int>(got.begin(), got.end()), expected) << "step " << step;
      other_labels += static_cast<int>(expected.size()) - 1;
    });
    const mapping::FusionMaps& m = agent.mapBuilder().maps();
    if (!checked) {
      EXPECT_EQ(other_labels, 0);
      EXPECT_EQ(m.multi_vlm.size(), 0);
      continue;
    }
    EXPECT_GT(other_labels, 0);  // the bathroom's other objects were detected and asked about
    // Every labelled cell carries a mean score of the frames that labelled it, and the TPM's
    // crop reads CMap_multi times that mean.
    int labelled = 0;
    for (int r = 0; r < m.geometry.rows(); ++r) {
      for (int c = 0; c < m.geometry.cols(); ++c) {
        if (m.multi_label(r, c) < 0) continue;
        ++labelled;
        EXPECT_GT(m.multi_vlm_frames(r, c), 0);
        EXPECT_GE(m.multi_vlm(r, c), 0.0f);
        EXPECT_LE(m.multi_vlm(r, c), 1.0f);
        EXPECT_LT(m.checkedMultiConfidence(r, c), m.multi_confidence(r, c));
      }
    }
    EXPECT_GT(labelled, 0);
  }
}

TEST(LocalPlanner, TurnsTowardTheWaypointAndChecksTheCorridor) {
  planning::GreedyLocalPlanner lp;
  core::ImageF32 far(640, 480, 1, 4.0f), wall(640, 480, 1, 0.5f);  // 0.5 = clipped: very near
  planning::LocalPlannerInput in;
  in.pose.yaw_rad = 0.0;
  in.depth = &far;
  in.waypoint_m = {1.0, 1.0};  // 45° left
  EXPECT_EQ(lp.next(in), core::Action::kTurnLeft);
  in.waypoint_m = {1.0, -1.0};
  EXPECT_EQ(lp.next(in), core::Action::kTurnRight);
  in.waypoint_m = {1.0, 0.05};
  EXPECT_EQ(lp.next(in), core::Action::kMoveForward);
  EXPECT_EQ(lp.blockingPoints(far), 0);
  EXPECT_GT(lp.blockingPoints(wall), 100);
  in.depth = &wall;
  EXPECT_NE(lp.next(in), core::Action::kMoveForward);
  lp.reset();
  in.depth = &far;
  in.collided = true;
  EXPECT_NE(lp.next(in), core::Action::kMoveForward);  // recover: never walk into it again
}

TEST(LocalPlanner, AfterAnEscapeFindsNoHeadingItTrustsTheMapUnlessItJustCollided) {
  planning::GreedyLocalPlanner lp;
  const core::ImageF32 wall(640, 480, 1, 0.5f);  // every heading reads blocked
  planning::LocalPlannerInput in;
  in.depth = &wall;
  in.waypoint_m = {2.0, 0.0};  // straight ahead at yaw 0
  int turns = 0;
  core::Action a = core::Action::kStop;
  for (int step = 0; step < 40; ++step) {
    a = lp.next(in);
    if (a == core::Action::kMoveForward) break;
    ASSERT_NE(a, core::Action::kStop);
    ++turns;
    in.pose.yaw_rad += core::degToRad(a == core::Action::kTurnLeft ? 30.0 : -30.0);
  }
  EXPECT_EQ(a, core::Action::kMoveForward);
  EXPECT_GE(turns, planning::GreedyLocalPlannerConfig{}.max_escape_turns);  // it tried first
  EXPECT_NEAR(std::abs(core::wrapAngle(in.pose.yaw_rad)), 0.0, 1e-9);       // toward the waypoint
  in.collided = true;  // that step hit something: never straight into it again
  EXPECT_NE(lp.next(in), core::Action::kMoveForward);
}

TEST(NavigationMap, ObstaclesAreInflatedByTheBodyAndVisitedCellsStayFree) {
  mapping::FusionMapBuilder b;
  b.reset(0);
  auto& m = const_cast<mapping::FusionMaps&>(b.maps());
  const core::CellIndex wall = m.geometry.index(Eigen::Vector2d(1.0, 0.0));
  for (int r = wall.row - 20; r <= wall.row + 20; ++r) m.obstacle(r, wall.col) = 1;
  m.explored.block(wall.row - 20, wall.col - 40, 41, 60).setOnes();
  b.touchRegion({wall.row - 20, wall.col - 40}, {wall.row + 20, wall.col + 20});
  const NavigationMap nav = buildNavigationMap(b, {}, {});
  auto blocked_at = [&](double x) { return nav.grid.blocked(nav.cell(Eigen::Vector2d(x, 0.0))); };
  EXPECT_TRUE(blocked_at(1.0));
  EXPECT_TRUE(blocked_at(1.0 - 0.18));  // within the body radius
  EXPECT_FALSE(blocked_at(1.0 - 0.45));
  const NavigationMap visited = buildNavigationMap(b, {Eigen::Vector2d(0.85, 0.0)}, {});
  EXPECT_FALSE(visited.grid.blocked(visited.cell(Eigen::Vector2d(0.85, 0.0))));
  // A body that walked along the wall inside its inflation by heading (on the way to a flight)
  // can plan back out the way it came: the cells between places a step apart are free too,
  // while places farther apart are not joined, nor places only visited.
  std::vector<Eigen::Vector2d> walk;
  for (int i = 0; i <= 4; ++i) walk.emplace_back(0.85, -0.25 * i);
  walk.push_back(walk.back());  // a turn in place: the same place twice
  const NavigationMap walked = buildNavigationMap(b, walk, {}, walk);
  for (double y = 0.0; y >= -1.0; y -= 0.02)
    EXPECT_FALSE(walked.grid.blocked(walked.cell(Eigen::Vector2d(0.85, y)))) << y;
  const NavigationMap visited_only = buildNavigationMap(b, walk, {});
  EXPECT_TRUE(visited_only.grid.blocked(visited_only.cell(Eigen::Vector2d(0.85, -0.1))));
  const std::vector<Eigen::Vector2d> jump{Eigen::Vector2d(0.85, 0.0), Eigen::Vector2d(0.85, -1.0)};
  const NavigationMap jumped = buildNavigationMap(b, jump, {}, jump);
  EXPECT_TRUE(jumped.grid.blocked(jumped.cell(Eigen::Vector2d(0.85, -0.5))));
}

TEST(NavigationMap, PathDistancesFromAPredictedPointGoRoundWalls) {
  mapping::FusionMapBuilder b;
  b.reset(0);
  auto& m = const_cast<mapping::FusionMaps&>(b.maps());
  const core::CellIndex wall = m.geometry.index(Eigen::Vector2d(1.0, 0.0));
  for (int r = wall.row - 20; r <= wall.row + 20; ++r) m.obstacle(r, wall.col) = 1;  // y ±1 m
  m.explored.block(wall.row - 20, wall.col - 40, 41, 60).setOnes();
  b.touchRegion({wall.row - 20, wall.col - 40}, {wall.row + 20, wall.col + 20});
  const NavigationMap nav = buildNavigationMap(b, {}, {});
  // A lies 1 m from the point through the wall, B 2 m away in the open.
  const std::vector<Eigen::Vector2d> cells{Eigen::Vector2d(1.5, 0.0), Eigen::Vector2d(-1.5, 0.0)};
  const auto d = pathDistancesFrom(nav, Eigen::Vector2d(0.5, 0.0), cells);
  ASSERT_TRUE(d.has_value());
  ASSERT_EQ(d->to_candidate_m.size(), 2u);
  EXPECT_GT(d->to_candidate_m[0], 2.6f);  // round the wall's end (y = 1.18 m with the body)
  EXPECT_LT(d->to_candidate_m[0], 4.0f);  // octile steps and the cost of passing near the wall
  EXPECT_NEAR(d->to_candidate_m[1], 2.0f, 0.15f);
  EXPECT_GE(d->max_m, d->to_candidate_m[0]);
  // A point in the wall starts from a free cell beside it, the step to it included.
  const auto in_wall = pathDistancesFrom(nav, Eigen::Vector2d(1.0, 0.0), cells);
  ASSERT_TRUE(in_wall.has_value());
  EXPECT_LT(std::min(in_wall->to_candidate_m[0], in_wall->to_candidate_m[1]), 2.7f);
  // A point beyond the grid starts from its edge (x = 3.5 m: the touched box and 1.5 m).
  const auto beyond = pathDistancesFrom(nav, Eigen::Vector2d(40.0, 0.0), cells);
  ASSERT_TRUE(beyond.has_value());
  EXPECT_NEAR(beyond->to_candidate_m[0], 38.5f, 0.3f);
  EXPECT_GT(beyond->to_candidate_m[1], beyond->to_candidate_m[0] + 3.0f);
  // Inside a solid 5 m block no free cell lies within 2 m: nothing.
  mapping::FusionMapBuilder solid;
  solid.reset(0);
  auto& sm = const_cast<mapping::FusionMaps&>(solid.maps());
  const core::CellIndex c = sm.geometry.index(Eigen::Vector2d::Zero());
  sm.obstacle.block(c.row - 50, c.col - 50, 101, 101).setOnes();
  sm.explored.block(c.row - 50, c.col - 50, 101, 101).setOnes();
  solid.touchRegion({c.row - 50, c.col - 50}, {c.row + 50, c.col + 50});
  EXPECT_FALSE(pathDistancesFrom(buildNavigationMap(solid, {}, {}), Eigen::Vector2d::Zero(), cells)
                   .has_value());
}

}  // namespace
}  // namespace sonar::policy
