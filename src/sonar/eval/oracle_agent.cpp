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
  const int layer = sim.layer();
  auto cell_of = [](const Eigen::Vector2d& p) {
    return std::make_pair(std::lround(p.x() / 0.05), std::lround(p.y() / 0.05));
  };
  ++visits_[cell_of(pose.position_m)];
  const auto here = field.at(pose.position_m, layer);
  if (here && *here <= stop_distance_m_) return core::Action::kStop;

  constexpr double kStep = 0.25, kTurn = M_PI / 6.0;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  // A step from p on layer l: the layer it ends on (-1: it does not fit) and where.
  struct Step {
    int layer;
    Eigen::Vector2d q;
  };
  auto step_from = [&](const Eigen::Vector2d& p, int l, double yaw) {
    const Eigen::Vector2d q = p + kStep * Eigen::Vector2d(std::cos(yaw), std::sin(yaw));
    return Step{world.stepLayer(l, p, q), q};
  };
  auto value = [&](const Step& s) {
    const auto d = field.at(s.q, s.layer);
    const auto seen = visits_.find(cell_of(s.q));
    return (d ? *d : kInf) + (seen == visits_.end() ? 0.0 : 0.3 * seen->second);
  };
  // Heading k (k turns left, negative: right): score the best of one and two steps ahead,
  // plus the turns it costs, so ties go to fewer turns.
  int best_k = 0;
  double best = kInf;
  for (int k = -5; k <= 6; ++k) {
    const double yaw = pose.yaw_rad + k * kTurn;
    const Step s = step_from(pose.position_m, layer, yaw);
    if (s.layer < 0) continue;
    double score = value(s);
    for (int j = -2; j <= 2; ++j) {
      const Step s2 = step_from(s.q, s.layer, yaw + j * kTurn);
      if (s2.layer >= 0) score = std::min(score, value(s2) + 1e-3 * std::abs(j));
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
