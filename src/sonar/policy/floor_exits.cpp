#include "sonar/policy/floor_exits.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <set>

#include <Eigen/Dense>

namespace sonar::policy {

StairMap::Key StairMap::key(const Eigen::Vector2d& p) const {
  return {static_cast<int>(std::floor(p.x() / config_.cell_m)),
          static_cast<int>(std::floor(p.y() / config_.cell_m))};
}

Eigen::Vector2d StairMap::centre(const Key& k) const {
  return {(k.first + 0.5) * config_.cell_m, (k.second + 0.5) * config_.cell_m};
}

void StairMap::add(const mapping::StairCues& cues) {
  for (const mapping::StairPoint& s : cues.rising) {
    // The lowest point: a side wall's cells then read the steps' height beside them, not the
    // railing's.
    const auto [it, added] = rising_.try_emplace(key(s.position_m), static_cast<float>(s.height_m));
    it->second = std::min(it->second, static_cast<float>(s.height_m));
  }
  for (const mapping::StairEdge& e : cues.drops) {
    DropCell& d = drops_[key(e.position_m)];
    d.direction_sum += e.direction;
    ++d.count;
  }
}

template <typename Map>
std::vector<std::vector<StairMap::Key>> StairMap::clusters(const Map& cells) const {
  std::vector<std::vector<Key>> out;
  std::set<Key> seen;
  const int j = config_.join_cells;
  for (const auto& entry : cells) {
    if (!seen.insert(entry.first).second) continue;
    std::vector<Key> group;
    std::deque<Key> open{entry.first};
    while (!open.empty()) {
      const Key k = open.front();
      open.pop_front();
      group.push_back(k);
      for (int dx = -j; dx <= j; ++dx) {
        for (int dy = -j; dy <= j; ++dy) {
          const Key n{k.first + dx, k.second + dy};
          if (cells.count(n) && seen.insert(n).second) open.push_back(n);
        }
      }
    }
    std::sort(group.begin(), group.end());
    out.push_back(std::move(group));
  }
  return out;
}

std::vector<StairExit> StairMap::exits() const {
  std::vector<StairExit> out = walked_;
  const FloorExitConfig& c = config_;
  for (const std::vector<Key>& group : clusters(rising_)) {
    if (static_cast<int>(group.size()) < c.min_rising_cells) continue;
    // Least squares h = a x + b y + e over the cells' lowest points: the flight rises along
    // (a, b).
    Eigen::MatrixXd a(group.size(), 3);
    Eigen::VectorXd h(group.size());
    double top = 0.0;
    for (std::size_t i = 0; i < group.size(); ++i) {
      const Eigen::Vector2d p = centre(group[i]);
      a.row(static_cast<Eigen::Index>(i)) << p.x(), p.y(), 1.0;
      h(static_cast<Eigen::Index>(i)) = rising_.at(group[i]);
      top = std::max(top, h(static_cast<Eigen::Index>(i)));
    }
    if (top < c.min_rise_m) continue;
    const Eigen::Vector3d fit = a.colPivHouseholderQr().solve(h);
    const Eigen::Vector2d gradient(fit.x(), fit.y());
    const double g = gradient.norm();
    if (!(g >= c.min_gradient && g <= c.max_gradient)) continue;
    const Eigen::Vector2d u = gradient / g, across(-u.y(), u.x());
    // The axis runs midway between the flight's sides (the cells' lateral extent; a mean
    // would lean to the side seen most).
    double s0 = 1e30, left = -1e30, right = 1e30;
    for (const Key& k : group) {
      const Eigen::Vector2d p = centre(k);
      s0 = std::min(s0, p.dot(u));
      left = std::max(left, p.dot(across));
      right = std::min(right, p.dot(across));
    }
    const double lateral = 0.5 * (left + right);
    StairExit e;
    e.up = true;
    e.direction = u;
    e.entry_m = (s0 - c.standoff_m) * u + lateral * across;
    e.cells = static_cast<int>(group.size());
    out.push_back(e);
  }
  for (const std::vector<Key>& group : clusters(drops_)) {
    if (static_cast<int>(group.size()) < c.min_drop_cells) continue;
    Eigen::Vector2d mean = Eigen::Vector2d::Zero(), look = Eigen::Vector2d::Zero();
    for (const Key& k : group) {
      mean += centre(k);
      look += drops_.at(k).direction_sum;
    }
    mean /= static_cast<double>(group.size());
    if (look.norm() < 1e-9) continue;
    look.normalize();
    // The edge runs across the flight: the drop is perpendicular to its longer axis, on the
    // side the camera looked to. A short edge (seen end on) keeps the looking direction.
    Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
    for (const Key& k : group) {
      const Eigen::Vector2d d = centre(k) - mean;
      cov += d * d.transpose();
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov);
    Eigen::Vector2d u = look;
    const double major = std::sqrt(std::max(0.0, eig.eigenvalues()(1)) / group.size());
    if (major >= 0.1) {
      const Eigen::Vector2d along = eig.eigenvectors().col(1);
      u = Eigen::Vector2d(-along.y(), along.x());
      if (u.dot(look) < 0.0) u = -u;
    }
    StairExit e;
    e.up = false;
    e.direction = u;
    e.entry_m = mean - c.standoff_m * u;
    e.cells = static_cast<int>(group.size());
    out.push_back(e);
  }
  return out;
}

}  // namespace sonar::policy
