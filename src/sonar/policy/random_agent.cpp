#include "sonar/policy/random_agent.hpp"

namespace sonar::policy {

void RandomAgent::reset(int /*goal_category*/, std::uint64_t seed) { rng_ = core::Rng(seed); }

core::Action RandomAgent::act(const core::Observation& /*observation*/) {
  if (rng_.bernoulli(config_.stop_probability)) return core::Action::kStop;
  switch (rng_.uniformInt(0, 2)) {
    case 0:
      return core::Action::kMoveForward;
    case 1:
      return core::Action::kTurnLeft;
    default:
      return core::Action::kTurnRight;
  }
}

}  // namespace sonar::policy
