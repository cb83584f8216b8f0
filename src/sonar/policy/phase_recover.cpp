// The recover phase: when the usual planning map (10 cm cells, inflated by the body) closes the
// way, the agent plans on the finer narrow-passage map: for the rest of the episode when no
// frontier is reachable, or for one lock that the usual map lets the body nowhere near.

#include <limits>

#include "sonar/policy/sonar_agent.hpp"

namespace sonar::policy {

std::optional<core::Action> SonarAgent::recoverOnNarrowMap() {
  if (narrow() || !config_.narrow.enabled) return std::nullopt;
  // Plan on the narrow-passage map from the next step; meanwhile turn in place, which the agent
  // would do anyway.
  narrow_step_ = step_;
  if (first_narrow_step_ < 0) first_narrow_step_ = step_;
  end_.no_frontier_steps = 0;
  return in(Phase::kRecover, core::Action::kTurnLeft);
}

bool SonarAgent::approachOnNarrowMap() {
  if (narrow() || !config_.narrow.enabled) return false;
  lock_.narrow = true;
  ++narrow_lock_approaches_;
  lock_.best_cost = std::numeric_limits<float>::infinity();  // path costs of another map
  lock_.best_step = step_;
  return true;
}

const NavigationMapConfig& SonarAgent::navigationConfig() const {
  return narrow() ? narrow_navigation_ : config_.navigation;
}

}  // namespace sonar::policy
