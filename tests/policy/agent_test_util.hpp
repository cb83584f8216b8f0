#pragma once

// Shared by the SONAR agent's tests: an agent with the default perception and the committed TPM,
// and an episode loop that reports how far from a view point the agent stopped.

#include <cmath>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "sim/test_worlds.hpp"
#include "sonar/core/categories.hpp"
#include "sonar/perception/simulated_detector.hpp"
#include "sonar/perception/simulated_vlm.hpp"
#include "sonar/policy/sonar_agent.hpp"
#include "sonar/prediction/target_prediction_module.hpp"
#include "sonar/sim/house_priors.hpp"
#include "sonar/sim/navigability.hpp"
#include "sonar/sim/simulator.hpp"
#include "sonar/sim/view_points.hpp"

namespace sonar::policy::test {

inline std::shared_ptr<prediction::TargetPredictor> committedTpm() {
  return std::make_shared<prediction::TargetPredictor>(
      std::string(SONAR_SOURCE_DIR) + "/models/tpm/tpm.pt", 1);
}

inline std::unique_ptr<perception::VlmScorer> defaultVlm() {
  return std::make_unique<perception::SimulatedVlm>(perception::RelatednessTable::fromLabelGivenRoom(
      sim::labelGivenRoomType(sim::defaultHousePriors())));
}

/// The agent with `detector` (the `default` simulated preset when null).
inline std::unique_ptr<SonarAgent> makeAgent(const SonarAgentConfig& config,
                                             std::unique_ptr<perception::Detector> detector = {}) {
  if (!detector)
    detector = std::make_unique<perception::SimulatedDetector>(perception::detectorPreset("default"));
  return std::make_unique<SonarAgent>(config, std::move(detector), defaultVlm(), committedTpm());
}

struct Outcome {
  bool stopped = false;
  int steps = 0;
  double view_point_distance_m = 1e9;
};

/// Called after each of the agent's steps with the step's index.
using StepObserver = std::function<void(int step)>;

/// Runs the agent in `scene` from `start` until STOP or `max_steps`; the distance is to the
/// nearest view point of the scene's goal objects of `category` (the success criterion).
inline Outcome run(SonarAgent& agent, const sim::Scene& scene, const core::Pose2& start,
            const std::string& category, int max_steps, std::uint64_t seed = 7,
            const StepObserver& observe = {}) {
  sim::Simulator sim({});
  const int goal = *core::labelId(category);
  const auto shared = std::make_shared<const sim::Scene>(scene);
  const core::Observation* obs = &sim.reset(shared, start, goal);
  agent.reset(goal, seed);
  Outcome out;
  for (; out.steps < max_steps; ++out.steps) {
    const core::Action a = agent.act(*obs);
    if (observe) observe(out.steps);
    obs = &sim.step(a);
    if (a == core::Action::kStop) {
      out.stopped = true;
      break;
    }
  }
  const sim::NavGrid grid = sim::buildNavGrid(scene, {});
  const sim::VisibilityOracle oracle(scene);
  for (const auto& o : scene.objects) {
    if (o.category != category) continue;
    for (const auto& v : sim::objectViewPoints(o, grid, oracle, {})) {
      out.view_point_distance_m =
          std::min(out.view_point_distance_m, (v - sim.pose().position_m).norm());
    }
  }
  return out;
}

/// An 8 m x 5 m bathroom with a toilet against the far wall, in view from x = 1 m.
inline sim::Scene bathroomWithToilet() {
  sim::Scene room = sim::test::boxRoom(8.0, 5.0);
  room.rooms[0].type = sim::RoomType::kBathroom;
  room.objects.push_back(sim::test::boxObject(1, "toilet", {7.2, 2.5, 0.25}, {0.7, 0.45, 0.5}));
  return room;
}

}  // namespace sonar::policy::test
