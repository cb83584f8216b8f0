#include "sonar/eval/oracle_agent.hpp"

#include <cmath>
#include <limits>

namespace sonar::eval {

OracleAgent::OracleAgent(const Privileged& privileged, double stop_distance_m)
    : privileged_(&privileged), stop_distance_m_(stop_distance_m) {}

void OracleAgent::reset(int /*goal_category*/, std::uint64_t /*seed*/) { visits_.clear(); }

core::Action OracleAgent::act(const core::Observation& /*observation*/) {
  const sim::Simulator& sim = *privileged_->simulator;
  const sim::GeodesicField& field = *privileged_->goal_distance;
  const sim::CollisionWorld& world = sim.collisionWorld();
  const core::Pose2 pose = sim.pose();
  auto cell_of = [](const Eigen::Vector2d& p) {
    return std::make_pair(std::lround(p.x() / 0.05), std::lround(p.y() / 0.05));
  };
  ++visits_[cell_of(pose.position_m)];
  const auto here = field.at(pose.position_m);
  if (here && *here <= stop_distance_m_) return core::Action::kStop;

  constexpr double kStep = 0.25, kTurn = M_PI / 6.0;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  auto step_from = [&](const Eigen::Vector2d& p, double yaw) -> std::pair<bool, Eigen::Vector2d> {
    const Eigen::Vector2d q = p + kStep * Eigen::Vector2d(std::cos(yaw), std::sin(yaw));
    return {world.bodyFits(q) && world.bodyFits(0.5 * (p + q)), q};
  };
  auto value = [&](const Eigen::Vector2d& p) {
    const auto d = field.at(p);
    const auto seen = visits_.find(cell_of(p));
    return (d ? *d : kInf) + (seen == visits_.end() ? 0.0 : 0.3 * seen->second);
  };
  // Heading k (k turns left, negative: right): score the best of one and two steps ahead,
  // plus the turns it costs, so ties go to fewer turns.
  int best_k = 0;
  double best = kInf;
  for (int k = -5; k <= 6; ++k) {
    const double yaw = pose.yaw_rad + k * kTurn;
    const auto [ok, q] = step_from(pose.position_m, yaw);
    if (!ok) continue;
    double score = value(q);
    for (int j = -2; j <= 2; ++j) {
      const auto [ok2, q2] = step_from(q, yaw + j * kTurn);
      if (ok2) score = std::min(score, value(q2) + 1e-3 * std::abs(j));
    }
    score += 1e-3 * std::abs(k);
    if (score < best) {
      best = score;
      best_k = k;
    }
  }
  if (best_k == 0) return best < kInf ? core::Action::kMoveForward : core::Action::kTurnLeft;
  return best_k > 0 ? core::Action::kTurnLeft : core::Action::kTurnRight;
}

}  // namespace sonar::eval
