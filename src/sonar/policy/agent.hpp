#pragma once

#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "sonar/core/action.hpp"
#include "sonar/core/observation.hpp"

namespace sonar::policy {

/// An ObjectNav agent: told a goal category, it turns observations into actions.
/// One instance serves one episode at a time; the runner gives each worker its own.
class Agent {
 public:
  virtual ~Agent() = default;
  /// Starts an episode. `goal_category` is a goal id (0..20); `seed` seeds any randomness so
  /// results do not depend on which worker ran the episode.
  virtual void reset(int goal_category, std::uint64_t seed) = 0;
  /// The next action for this observation (Observation::step counts actions so far).
  virtual core::Action act(const core::Observation& observation) = 0;
  /// Name used in results ("random", "sonar", ...).
  virtual std::string name() const = 0;
  /// Facts about the finished episode the agent wants recorded (locks, stop reason, ...);
  /// written as `agent_info` in the episode's results line. Empty by default.
  virtual nlohmann::json episodeInfo() const { return nlohmann::json::object(); }
  /// Whether act() reads Observation::rgb. When neither the agent nor an observer does, the
  /// evaluation runner tells the simulator not to shade RGB, which changes nothing else.
  virtual bool usesRgb() const { return true; }
};

}  // namespace sonar::policy
