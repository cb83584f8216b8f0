#pragma once

#include <map>
#include <utility>

#include "sonar/eval/runner.hpp"

namespace sonar::eval {

/// The oracle: the single agent allowed ground truth (DESIGN.md §3). It reads the world pose
/// and the geodesic distance to the goal's view points, and greedily takes the action whose
/// next one or two steps lower that distance most (a forward step, or the turn towards the
/// best heading), calling STOP within `stop_distance_m` of a view point. Positions it has
/// already stood on score a little worse, so it cannot cycle where the greedy choice ties.
/// Validates metrics, view points and the body: if it fails, one of them is wrong.
class OracleAgent : public policy::Agent {
 public:
  explicit OracleAgent(const Privileged& privileged, double stop_distance_m = kSuccessDistanceM);
  void reset(int goal_category, std::uint64_t seed) override;
  core::Action act(const core::Observation& observation) override;
  std::string name() const override { return "oracle"; }
  bool usesRgb() const override { return false; }

 private:
  const Privileged* privileged_;
  double stop_distance_m_;
  std::map<std::pair<long, long>, int> visits_;  ///< 5 cm cells stood on this episode.
};

}  // namespace sonar::eval
