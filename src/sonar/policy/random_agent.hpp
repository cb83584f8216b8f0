#pragma once

#include "sonar/core/rng.hpp"
#include "sonar/policy/agent.hpp"

namespace sonar::policy {

struct RandomAgentConfig {
  double stop_probability = 0.01;  ///< Chance of STOP at each step; otherwise a uniform move.
};

/// Baseline: uniformly random MOVE_FORWARD / TURN_LEFT / TURN_RIGHT, STOP with a small
/// probability. Sees nothing.
class RandomAgent : public Agent {
 public:
  explicit RandomAgent(const RandomAgentConfig& config = {}) : config_(config), rng_(0) {}
  void reset(int goal_category, std::uint64_t seed) override;
  core::Action act(const core::Observation& observation) override;
  std::string name() const override { return "random"; }
  bool usesRgb() const override { return false; }

 private:
  RandomAgentConfig config_;
  core::Rng rng_;
};

}  // namespace sonar::policy
