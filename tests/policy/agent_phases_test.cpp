// The SONAR agent's episode phases (Phase), each in a room built to need it.

#include <algorithm>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "policy/agent_test_util.hpp"
#include "sim/test_worlds.hpp"
#include "sonar/core/categories.hpp"
#include "sonar/perception/simulated_detector.hpp"
#include "sonar/perception/simulated_vlm.hpp"
#include "sonar/policy/sonar_agent.hpp"
#include "sonar/sim/house_priors.hpp"

namespace sonar::policy {
namespace {

using test::makeAgent;
using test::Outcome;
using test::run;

struct PhaseLog {
  Outcome outcome;
  std::vector<Phase> phases;  // per step
  nlohmann::json info;
};

PhaseLog runLogged(SonarAgent& agent, const sim::Scene& room, const core::Pose2& start,
                   const std::string& category, int max_steps) {
  PhaseLog log;
  log.outcome = run(agent, room, start, category, max_steps, 7,
                    [&](int) { log.phases.push_back(agent.lastStep().phase); });
  log.info = agent.episodeInfo();
  return log;
}

int count(const std::vector<Phase>& phases, Phase p) {
  return static_cast<int>(std::count(phases.begin(), phases.end(), p));
}

/// The phase steps of agent_info add up to the episode and match the per-step trace
/// (`change_floor` is written only where floors played a part: absent reads 0).
void expectPhaseStepsMatch(const PhaseLog& log) {
  int total = 0;
  for (int p = 0; p < kNumPhases; ++p) {
    const Phase phase = static_cast<Phase>(p);
    const int steps = log.info["phase_steps"].value(phaseName(phase), 0);
    EXPECT_EQ(steps, count(log.phases, phase)) << phaseName(phase);
    EXPECT_TRUE(phase == Phase::kChangeFloor || log.info["phase_steps"].contains(phaseName(phase)))
        << phaseName(phase);
    total += steps;
  }
  EXPECT_EQ(total, static_cast<int>(log.phases.size()));
}

/// An empty 14 m x 4 m room (no toilet in it), too long to see all of from one end.
sim::Scene emptyRoom() {
  sim::Scene room = sim::test::boxRoom(14.0, 4.0);
  room.rooms[0].type = sim::RoomType::kBathroom;
  return room;
}

TEST(AgentPhases, WithoutTheTargetItLooksAroundExploresRecoversOnceAndEndsTheGame) {
  // The clean detector: no false toilet for the end game to try.
  SonarAgentConfig config;
  auto agent = makeAgent(
      config, std::make_unique<perception::SimulatedDetector>(perception::detectorPreset("clean")));
  core::Pose2 start;
  start.position_m = {1.0, 2.0};
  const PhaseLog log = runLogged(*agent, emptyRoom(), start, "toilet", 400);
  ASSERT_TRUE(log.outcome.stopped);
  ASSERT_GT(log.phases.size(), static_cast<std::size_t>(config.initial_spin_turns));
  for (int i = 0; i < config.initial_spin_turns; ++i) EXPECT_EQ(log.phases[i], Phase::kLookAround);
  EXPECT_GE(count(log.phases, Phase::kExplore), 1);
  EXPECT_GE(log.info["frontier_choices"].get<int>(), 1);
  // Nothing reachable left: one step switches to the narrow-passage map, then the end game turns
  // in place for its patience and stops.
  EXPECT_EQ(count(log.phases, Phase::kRecover), 1);
  EXPECT_EQ(count(log.phases, Phase::kEndGame), config.no_frontier_patience_steps + 1);
  EXPECT_EQ(log.phases.back(), Phase::kEndGame);
  EXPECT_EQ(log.info["stop_reason"], "no_frontier");
  EXPECT_EQ(count(log.phases, Phase::kApproach) + count(log.phases, Phase::kVerify), 0);
  // The phases come in that order: no exploring after the end game began.
  const auto first_end = std::find(log.phases.begin(), log.phases.end(), Phase::kEndGame);
  EXPECT_EQ(std::find(first_end, log.phases.end(), Phase::kExplore), log.phases.end());
  expectPhaseStepsMatch(log);
}

/// The lengths of the runs of look-around steps, in order.
std::vector<int> lookAroundRuns(const std::vector<Phase>& phases) {
  std::vector<int> runs;
  for (std::size_t i = 0; i < phases.size(); ++i) {
    if (phases[i] != Phase::kLookAround) continue;
    if (i == 0 || phases[i - 1] != Phase::kLookAround) runs.push_back(0);
    ++runs.back();
  }
  return runs;
}

TEST(AgentPhases, ALookAroundEveryFewMetresTurnsInPlaceAtAReachedFrontierGoal) {
  SonarAgentConfig config;
  core::Pose2 start;
  start.position_m = {1.0, 2.0};
  const auto episode = [&](const SonarAgentConfig& c) {
    auto agent = makeAgent(
        c, std::make_unique<perception::SimulatedDetector>(perception::detectorPreset("clean")));
    return runLogged(*agent, emptyRoom(), start, "toilet", 400);
  };
  // Off (the default): the one look-around of the start.
  const PhaseLog off = episode(config);
  EXPECT_EQ(lookAroundRuns(off.phases), std::vector<int>{config.initial_spin_turns});

  config.look_around_every_m = 3.0;
  const PhaseLog on = episode(config);
  const std::vector<int> runs = lookAroundRuns(on.phases);
  // The 14 m room is walked along: at least one more look-around, each a whole turn, each
  // after exploring and none before the agent has walked 3 m.
  ASSERT_GE(runs.size(), 2u);
  for (const int r : runs) EXPECT_EQ(r, config.initial_spin_turns);
  const auto second =
      std::find(on.phases.begin() + config.initial_spin_turns, on.phases.end(), Phase::kLookAround);
  EXPECT_EQ(*(second - 1), Phase::kExplore);
  const int forwards_before =
      static_cast<int>(std::count(on.phases.begin(), second, Phase::kExplore));
  EXPECT_GE(forwards_before * config.local_planner.step_m, config.look_around_every_m);
  EXPECT_EQ(on.info["stop_reason"], "no_frontier");
  expectPhaseStepsMatch(on);
}

/// A corridor [0, 12] x [0, 2] with a 3 m x 3 m room off its north side over x in [7, 10].
sim::Scene corridorWithASideRoom() {
  sim::Scene s = sim::test::emptyScene("corridor_side_room");
  sim::Room room;
  room.id = 0;
  room.type = sim::RoomType::kHallway;
  room.polygon = {{0, 0}, {12, 0}, {12, 2}, {10, 2}, {10, 5}, {7, 5}, {7, 2}, {0, 2}};
  s.rooms.push_back(room);
  s.walls = sim::test::wallsAround(room.polygon, 0, 0.1);
  return s;
}

TEST(AgentPhases, APartialLookAroundTurnsOnlyTowardUnseenFloor) {
  SonarAgentConfig config;
  config.look_around_every_m = 3.0;
  core::Pose2 start;
  start.position_m = {1.0, 1.0};
  const auto runs = [&](double min_unseen_m2) {
    SonarAgentConfig c = config;
    c.look_around_min_unseen_m2 = min_unseen_m2;
    auto agent = makeAgent(
        c, std::make_unique<perception::SimulatedDetector>(perception::detectorPreset("clean")));
    const PhaseLog log = runLogged(*agent, corridorWithASideRoom(), start, "toilet", 400);
    expectPhaseStepsMatch(log);
    return lookAroundRuns(log.phases);
  };
  // More unseen floor than a 3 m sector holds (2.4 m²): never worth a turn.
  EXPECT_EQ(runs(10.0), std::vector<int>{config.initial_spin_turns});
  // Any unseen floor: turns, but never the whole way round (the frame already shows three of
  // the twelve sectors, so at most 9 turns either way).
  const std::vector<int> any = runs(1e-6);
  ASSERT_GE(any.size(), 2u);
  EXPECT_EQ(any.front(), config.initial_spin_turns);
  for (std::size_t i = 1; i < any.size(); ++i) {
    EXPECT_GE(any[i], 1);
    EXPECT_LE(any[i], 9);
  }
}

/// The toilet episode of test::bathroomWithToilet from x = 1 m, with `config`.
PhaseLog toiletEpisode(const SonarAgentConfig& config) {
  auto agent = makeAgent(config);
  core::Pose2 start;
  start.position_m = {1.0, 2.0};
  return runLogged(*agent, test::bathroomWithToilet(), start, "toilet", 200);
}

/// A picture on the far wall of a living room, 1.4 to 1.9 m up: from 0.8 m the frame
/// (0.88 m up, ±31° vertically) shows none of it.
PhaseLog pictureEpisode(const SonarAgentConfig& config) {
  sim::Scene room = sim::test::boxRoom(8.0, 5.0);
  room.objects.push_back(sim::test::boxObject(1, "picture", {7.93, 2.5, 1.65}, {0.04, 0.8, 0.5}));
  auto agent = makeAgent(
      config, std::make_unique<perception::SimulatedDetector>(perception::detectorPreset("clean")));
  core::Pose2 start;
  start.position_m = {1.0, 2.5};
  return runLogged(*agent, room, start, "picture", 200);
}

TEST(AgentPhases, AHighObjectIsApproachedToWhereTheFrameShowsItNotUnderIt) {
  const PhaseLog off = pictureEpisode({});
  // Without the check: in the stop range and at the closest point the frame shows none of it,
  // and the lock is given up.
  EXPECT_GE(off.info["lock_rejections"].value("not visible from the closest point", 0), 1);
  EXPECT_GT(off.outcome.view_point_distance_m, 0.1);
  SonarAgentConfig config;
  config.vertical_view_check = true;
  const PhaseLog on = pictureEpisode(config);
  ASSERT_TRUE(on.outcome.stopped);
  EXPECT_EQ(on.info["lock_rejections"].value("not visible from the closest point", 0), 0);
  EXPECT_LE(on.outcome.view_point_distance_m, 0.1);
  expectPhaseStepsMatch(on);
}

TEST(AgentPhases, ApproachStopsInRangeWithTheTargetInTheFrame) {
  const PhaseLog log = toiletEpisode({});
  ASSERT_TRUE(log.outcome.stopped);
  EXPECT_EQ(log.phases.back(), Phase::kApproach);
  EXPECT_EQ(log.info["stop_reason"], "target_reached");
  EXPECT_GE(count(log.phases, Phase::kApproach), 10);  // ~6 m of walking
  EXPECT_EQ(count(log.phases, Phase::kVerify), 0);
  EXPECT_LE(log.outcome.view_point_distance_m, 0.1);
  expectPhaseStepsMatch(log);
}

TEST(AgentPhases, VerifyStopsAtTheClosestReachablePointOnceTheTargetIsInTheFrame) {
  // With no stop range the approach always ends at the closest point the map lets the body
  // reach; from there the verify phase faces the lock and stops when the frame shows it.
  SonarAgentConfig config;
  config.stop_distance_m = 0.0;
  const PhaseLog log = toiletEpisode(config);
  ASSERT_TRUE(log.outcome.stopped);
  EXPECT_EQ(log.phases.back(), Phase::kVerify);
  EXPECT_EQ(log.info["stop_reason"], "closest_reachable_point");
  EXPECT_GE(count(log.phases, Phase::kApproach), 10);
  EXPECT_LE(log.outcome.view_point_distance_m, 0.1);
  expectPhaseStepsMatch(log);
}

/// Simulated for this test: the clean detector, except that for the first `frames` frames it
/// reports every cabinet as a confident toilet (a hallucination that a nearer look undoes).
class HallucinatingDetector : public perception::Detector {
 public:
  explicit HallucinatingDetector(int frames)
      : inner_(perception::detectorPreset("clean")), frames_(frames) {}
  void reset(std::uint64_t seed) override {
    inner_.reset(seed);
    frame_ = 0;
  }
  perception::DetectionResult detect(const core::Observation& obs,
                                     const std::vector<int>& prompts) override {
    perception::DetectionResult r = inner_.detect(obs, prompts);
    if (frame_++ < frames_) {
      for (core::Detection& d : r.detections) {
        if (d.label != *core::labelId("cabinet")) continue;
        d.label = *core::labelId("toilet");
        d.confidence = 0.95;
      }
    }
    return r;
  }
  std::string name() const override { return "hallucinating"; }

 private:
  perception::SimulatedDetector inner_;
  int frames_ = 0, frame_ = 0;
};

/// A bathroom with no toilet, a cabinet `length_m` long along its far wall (the test detectors
/// see it as one).
sim::Scene bathroomWithACabinet(double length_m = 0.9) {
  sim::Scene room = sim::test::boxRoom(8.0, 5.0);
  room.rooms[0].type = sim::RoomType::kBathroom;
  room.objects.push_back(
      sim::test::boxObject(1, "cabinet", {4.6, 2.5, 0.45}, {0.5, length_m, 0.9}));
  return room;
}

TEST(AgentPhases, VerifyRejectsALockTheFrameNoLongerShows) {
  // A cabinet at the far wall is seen as a toilet during the look-around only.
  const sim::Scene room = bathroomWithACabinet();
  SonarAgentConfig config;
  config.vlm_verify_min_score = -1.0;  // the detector's checks alone (the VLM's: below)
  config.vlm_keep_min_score = -1.0;
  auto agent = makeAgent(config, std::make_unique<HallucinatingDetector>(12));
  core::Pose2 start;
  start.position_m = {1.0, 2.5};
  const PhaseLog log = runLogged(*agent, room, start, "toilet", 400);
  EXPECT_GE(log.info["locks"].get<int>(), 1);
  EXPECT_GE(log.info["false_locks"].get<int>(), 1);
  const auto& reasons = log.info["lock_rejections"];
  EXPECT_GE(reasons.value("not seen when approached", 0) +
                reasons.value("not visible from the closest point", 0),
            1)
      << reasons.dump();
  EXPECT_NE(log.info["stop_reason"], "target_reached");
  EXPECT_NE(log.info["stop_reason"], "closest_reachable_point");
  // Locked during the look-around (a lock goes before it), approached, then faced from the
  // closest point until the frames had shown no toilet often enough.
  EXPECT_GE(count(log.phases, Phase::kApproach), 1);
  EXPECT_GE(count(log.phases, Phase::kVerify), 1);
  expectPhaseStepsMatch(log);
}

/// The default simulated VLM without its noise (the test's scores are exact).
std::unique_ptr<perception::VlmScorer> quietVlm() {
  perception::SimulatedVlmConfig quiet;
  quiet.logit_noise_sd = 0.0;
  return std::make_unique<perception::SimulatedVlm>(
      perception::RelatednessTable::fromLabelGivenRoom(
          sim::labelGivenRoomType(sim::defaultHousePriors())),
      quiet);
}

TEST(AgentPhases, TheVlmRejectsALockItDoesNotSeeAndConfirmsOneItSees) {
  // A cabinet seen as a toilet in every frame, confidently: the detector's verification cannot
  // reject it, the VLM (which sees a cabinet in a bathroom) can.
  const sim::Scene room = bathroomWithACabinet();
  core::Pose2 start;
  start.position_m = {1.0, 2.5};
  const SonarAgentConfig asks;  // the default asks the VLM
  ASSERT_GE(asks.vlm_verify_min_score, 0.0);
  SonarAgentConfig without = asks;
  without.vlm_verify_min_score = -1.0;
  for (const bool ask : {false, true}) {
    SonarAgent agent(ask ? asks : without, std::make_unique<HallucinatingDetector>(1000000),
                     quietVlm(), test::committedTpm());
    const PhaseLog log = runLogged(agent, room, start, "toilet", 300);
    if (!ask) {
      EXPECT_EQ(log.info["stop_reason"], "target_reached") << log.info.dump();
      continue;
    }
    EXPECT_GE(log.info["lock_rejections"].value("the VLM does not see it", 0), 1)
        << log.info.dump();
    EXPECT_NE(log.info["stop_reason"], "target_reached");
    EXPECT_NE(log.info["stop_reason"], "closest_reachable_point");
    expectPhaseStepsMatch(log);
  }
  // A real toilet: the VLM sees it and the agent stops there.
  SonarAgent agent(
      asks, std::make_unique<perception::SimulatedDetector>(perception::detectorPreset("default")),
      quietVlm(), test::committedTpm());
  start.position_m = {1.0, 2.0};
  const PhaseLog log = runLogged(agent, test::bathroomWithToilet(), start, "toilet", 200);
  EXPECT_EQ(log.info["stop_reason"], "target_reached");
  EXPECT_LE(log.outcome.view_point_distance_m, 0.1);
  EXPECT_EQ(log.info["lock_rejections"].value("the VLM does not see it", 0), 0);
}

/// A VLM that counts the frames it is asked about.
class CountingVlm : public perception::VlmScorer {
 public:
  explicit CountingVlm(int* calls) : inner_(quietVlm()), calls_(calls) {}
  perception::VlmResult score(const core::Observation& obs, int target) override {
    ++*calls_;
    return inner_->score(obs, target);
  }
  std::string name() const override { return "counting"; }

 private:
  std::unique_ptr<perception::VlmScorer> inner_;
  int* calls_;
};

TEST(AgentPhases, FrontierWithTheVlmChecksRejectsWhatTheVlmDoesNotSee) {
  // The cabinet seen as a toilet in every frame (above): `frontier` asks no VLM and stops at it;
  // with nearest_frontier_vlm_checks it asks, and the VLM rejects the lock as SONAR's does. The
  // FBE baseline never asks, whatever the option says.
  const sim::Scene room = bathroomWithACabinet();
  core::Pose2 start;
  start.position_m = {1.0, 2.5};
  SonarAgentConfig frontier;
  frontier.exploration = Exploration::kNearestFrontier;
  ASSERT_FALSE(frontier.nearest_frontier_vlm_checks);
  SonarAgentConfig checks = frontier;
  checks.nearest_frontier_vlm_checks = true;
  SonarAgentConfig fbe = checks;
  fbe.targeting = Targeting::kFirstDetection;
  for (const SonarAgentConfig* config : {&frontier, &checks, &fbe}) {
    int vlm_calls = 0;
    SonarAgent agent(*config, std::make_unique<HallucinatingDetector>(1000000),
                     std::make_unique<CountingVlm>(&vlm_calls), test::committedTpm());
    const PhaseLog log = runLogged(agent, room, start, "toilet", 300);
    const int vlm_rejections = log.info["lock_rejections"].value("the VLM does not see it", 0);
    if (config == &checks) {
      EXPECT_EQ(vlm_calls, static_cast<int>(log.phases.size()));  // every frame acted on
      EXPECT_GE(vlm_rejections, 1) << log.info.dump();
      EXPECT_NE(log.info["stop_reason"], "target_reached");
      EXPECT_NE(log.info["stop_reason"], "closest_reachable_point");
    } else {
      EXPECT_EQ(vlm_calls, 0);
      EXPECT_EQ(vlm_rejections, 0) << log.info.dump();
      EXPECT_TRUE(log.info["stop_reason"] == "target_reached" ||
                  log.info["stop_reason"] == "closest_reachable_point")
          << log.info.dump();
    }
    expectPhaseStepsMatch(log);
  }
}

TEST(AgentPhases, AVlmRejectionCoversTheLookAlikeOverItsOwnRadius) {
  // A 2.4 m cabinet along the far wall, seen as a toilet in every frame: the VLM rejects the
  // part the agent locked, and with the usual 0.75 m the rest of it locks again; with
  // vlm_reject_radius_m covering the cabinet, one rejection is the end of it (until the end
  // game gives every rejected lock its second chance).
  const sim::Scene room = bathroomWithACabinet(2.4);
  core::Pose2 start;
  start.position_m = {1.0, 2.5};
  auto vlmRejectionsBeforeTheEndGame = [&](const SonarAgentConfig& config) {
    SonarAgent agent(config, std::make_unique<HallucinatingDetector>(1000000), quietVlm(),
                     test::committedTpm());
    const PhaseLog log = runLogged(agent, room, start, "toilet", 300);
    EXPECT_NE(log.info["stop_reason"], "target_reached") << log.info.dump();
    expectPhaseStepsMatch(log);
    const auto end_game = std::find(log.phases.begin(), log.phases.end(), Phase::kEndGame);
    EXPECT_NE(end_game, log.phases.end());
    const int end_step = static_cast<int>(end_game - log.phases.begin());
    int n = 0;
    for (const auto& entry : log.info["lock_log"]) {
      if (entry["step"].get<int>() < end_step && entry["outcome"] == "the VLM does not see it") ++n;
    }
    return n;
  };
  const SonarAgentConfig usual;
  ASSERT_EQ(usual.vlm_reject_radius_m, 0.0);  // reject_radius_m, as every other rejection
  SonarAgentConfig wide = usual;
  wide.vlm_reject_radius_m = 2.5;
  const int again = vlmRejectionsBeforeTheEndGame(usual);
  EXPECT_GE(again, 3);
  EXPECT_EQ(vlmRejectionsBeforeTheEndGame(wide), 1) << "against " << again;
}

/// Simulated for this test: the clean detector, blind to the toilet from `near_m` to `far_m`
/// (judged by the depth at its box's centre), as a real detector loses an object it saw from
/// farther.
class BlindBandDetector : public perception::Detector {
 public:
  BlindBandDetector(float near_m, float far_m)
      : inner_(perception::detectorPreset("clean")), near_m_(near_m), far_m_(far_m) {}
  void reset(std::uint64_t seed) override { inner_.reset(seed); }
  perception::DetectionResult detect(const core::Observation& obs,
                                     const std::vector<int>& prompts) override {
    perception::DetectionResult r = inner_.detect(obs, prompts);
    std::vector<core::Detection> kept;
    for (core::Detection& d : r.detections) {
      const float z = obs.depth.at((d.box.y0 + d.box.y1) / 2, (d.box.x0 + d.box.x1) / 2);
      if (d.label == *core::labelId("toilet") && z > near_m_ && z < far_m_) continue;
      kept.push_back(std::move(d));
    }
    r.detections = std::move(kept);
    return r;
  }
  std::string name() const override { return "blind band"; }

 private:
  perception::SimulatedDetector inner_;
  float near_m_, far_m_;
};

/// The toilet of test::bathroomWithToilet() sought from 1 m in front of it, with the detector
/// blind to it from `near_m` to `far_m`, by an agent with `config` and by the same agent with
/// the VLM's keep turned off (`without_keep`).
struct BlindBandRuns {
  PhaseLog with_keep, without_keep;
};

BlindBandRuns blindBandToiletRuns(const SonarAgentConfig& config, float near_m, float far_m) {
  core::Pose2 start;
  start.position_m = {1.0, 2.0};
  SonarAgentConfig counts = config;
  counts.vlm_keep_min_score = -1.0;
  auto runWith = [&](const SonarAgentConfig& c) {
    SonarAgent agent(c, std::make_unique<BlindBandDetector>(near_m, far_m), quietVlm(),
                     test::committedTpm());
    return runLogged(agent, test::bathroomWithToilet(), start, "toilet", 300);
  };
  return {runWith(config), runWith(counts)};
}

TEST(AgentPhases, TheVlmKeepsALockTheDetectorLosesOnTheWay) {
  const SonarAgentConfig keeps;  // the default keeps
  ASSERT_GE(keeps.vlm_keep_min_score, 0.0);
  const BlindBandRuns runs = blindBandToiletRuns(keeps, 1.0f, 2.0f);
  // Without the keep, three misses from 1 to 2 m reject the lock.
  EXPECT_GE(runs.without_keep.info["lock_rejections"].value("not seen when approached", 0), 1)
      << runs.without_keep.info.dump();
  const PhaseLog& log = runs.with_keep;
  EXPECT_EQ(log.info["lock_rejections"].value("not seen when approached", 0), 0) << log.info.dump();
  EXPECT_EQ(log.info["stop_reason"], "target_reached");
  EXPECT_LE(log.outcome.view_point_distance_m, 0.1);
  expectPhaseStepsMatch(log);
}

TEST(AgentPhases, AtTheClosestPointAConfirmedLockTheVlmSeesIsStoppedAt) {
  // The detector confirms the toilet from 1.6 to 2 m and then loses it for good.
  SonarAgentConfig keeps;
  keeps.vlm_stop_at_closest_point = true;
  const BlindBandRuns runs = blindBandToiletRuns(keeps, 0.0f, 1.6f);
  EXPECT_GE(runs.without_keep.info["false_locks"].get<int>(), 1) << runs.without_keep.info.dump();
  EXPECT_NE(runs.without_keep.info["stop_reason"], "closest_point_vlm_sees_it");
  const PhaseLog& log = runs.with_keep;
  EXPECT_EQ(log.info["stop_reason"], "closest_point_vlm_sees_it") << log.info.dump();
  EXPECT_EQ(log.info["false_locks"].get<int>(), 0);
  EXPECT_LE(log.outcome.view_point_distance_m, 0.1);
  expectPhaseStepsMatch(log);
}

TEST(AgentPhases, ALockNotVisibleFromTheClosestPointGetsASecondLookFromFarther) {
  // The detector sees the toilet only from 0.9 m on (depth at its box; as the frame loses a
  // picture high on a wall up close); the closest reachable point is nearer than that.
  SonarAgentConfig plain;
  plain.vlm_keep_min_score = -1.0;  // every miss counts
  SonarAgentConfig second = plain;
  second.standoff_view_m = 1.1;
  core::Pose2 start;
  start.position_m = {1.0, 2.0};
  auto runWith = [&](const SonarAgentConfig& c) {
    SonarAgent agent(c, std::make_unique<BlindBandDetector>(0.0f, 0.9f), quietVlm(),
                     test::committedTpm());
    return runLogged(agent, test::bathroomWithToilet(), start, "toilet", 300);
  };
  const PhaseLog without = runWith(plain);
  EXPECT_GE(without.info["lock_rejections"].value("not visible from the closest point", 0), 1)
      << without.info.dump();
  const PhaseLog with = runWith(second);
  EXPECT_EQ(with.info["lock_rejections"].value("not visible from the closest point", 0), 0)
      << with.info.dump();
  EXPECT_TRUE(with.outcome.stopped) << with.info.dump();
  EXPECT_LE(with.outcome.view_point_distance_m, 0.1) << with.info.dump();
  expectPhaseStepsMatch(with);
}

SonarAgentConfig fbeConfig() {
  SonarAgentConfig config;
  config.exploration = Exploration::kNearestFrontier;
  config.targeting = Targeting::kFirstDetection;
  return config;
}

TEST(FbeBaseline, GoesToTheFirstDetectionAndStopsThereWithGeometryMapsOnly) {
  auto agent = makeAgent(fbeConfig());
  EXPECT_EQ(agent->name(), "fbe");
  core::Pose2 start;
  start.position_m = {1.0, 2.0};
  const PhaseLog log = runLogged(*agent, test::bathroomWithToilet(), start, "toilet", 200);
  ASSERT_TRUE(log.outcome.stopped);
  EXPECT_LE(log.outcome.view_point_distance_m, 0.1);
  EXPECT_EQ(log.info["locks"].get<int>(), 1);
  // No detection reaches the semantic maps.
  const auto& maps = agent->mapBuilder().maps();
  EXPECT_EQ(maps.target_confidence.maxCoeff(), 0.0f);
  EXPECT_EQ(maps.multi_confidence.maxCoeff(), 0.0f);
  expectPhaseStepsMatch(log);
}

TEST(FbeBaseline, StopsAtAHallucinationThatFrontierRejects) {
  // The cabinet seen as a toilet during the look-around (VerifyRejectsALockTheFrameNoLongerShows):
  // fbe does not look again and stops at it; frontier, with SONAR's verification, does not.
  const sim::Scene room = bathroomWithACabinet();
  core::Pose2 start;
  start.position_m = {1.0, 2.5};
  auto fbe = makeAgent(fbeConfig(), std::make_unique<HallucinatingDetector>(12));
  const PhaseLog f = runLogged(*fbe, room, start, "toilet", 400);
  ASSERT_TRUE(f.outcome.stopped);
  EXPECT_TRUE(f.info["stop_reason"] == "target_reached" ||
              f.info["stop_reason"] == "closest_reachable_point")
      << f.info.dump();
  EXPECT_EQ(f.info["false_locks"].get<int>(), 0);
  EXPECT_LT(f.outcome.steps, 80);
  SonarAgentConfig frontier;
  frontier.exploration = Exploration::kNearestFrontier;
  auto verified = makeAgent(frontier, std::make_unique<HallucinatingDetector>(12));
  const PhaseLog v = runLogged(*verified, room, start, "toilet", 400);
  EXPECT_GE(v.info["false_locks"].get<int>(), 1);
  EXPECT_NE(v.info["stop_reason"], "target_reached");
}

}  // namespace
}  // namespace sonar::policy
