// The end game: nothing left to explore on any map. Locks found false get one more chance, the
// best remaining evidence below the lock threshold is approached and verified like a lock, and
// after a while of turning in place (the map may still change) the agent stops.

#include <algorithm>

#include "sonar/policy/sonar_agent.hpp"

namespace sonar::policy {

core::Action SonarAgent::endGame(const StepContext& ctx) {
  // Verification can err: locks found false get one more chance.
  if (!end_.second_chance_used && false_locks_ > 0) {
    end_.second_chance_used = true;
    std::fill(rejected_.begin(), rejected_.end(), 0);
  }
  // With no lock, the best remaining evidence of the target is approached and verified like a
  // lock (a stop still needs the target in the frame there).
  if (!lock_.target && config_.endgame_min_confidence >= 0.0) {
    const auto [lo, hi] = builder_.touchedBounds();
    if (auto best = locker_.findBest(builder_.maps(), target_, lo, hi, rejected_,
                                     config_.endgame_min_confidence)) {
      adoptLock(std::move(*best));
      ++endgame_locks_;
      end_.no_frontier_steps = 0;
      trackLock(ctx);
      if (lock_.target) {
        if (const auto action = approachLock(ctx)) return *action;
      }
    }
  }
  // Turn in place a while in case the map changes.
  if (++end_.no_frontier_steps > config_.no_frontier_patience_steps)
    return stop(Phase::kEndGame, "no_frontier");
  return in(Phase::kEndGame, core::Action::kTurnLeft);
}

}  // namespace sonar::policy
