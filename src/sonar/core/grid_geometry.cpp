#include "sonar/core/grid_geometry.hpp"

#include <cassert>
#include <cmath>

namespace sonar::core {

GridGeometry::GridGeometry(const Eigen::Vector2d& origin_m, double resolution_m, int rows, int cols)
    : origin_m_(origin_m), resolution_m_(resolution_m), rows_(rows), cols_(cols) {
  assert(resolution_m > 0.0 && rows >= 0 && cols >= 0);
}

GridGeometry GridGeometry::covering(const Eigen::Vector2d& min_m, const Eigen::Vector2d& max_m,
                                    double resolution_m, double margin_m) {
  const Eigen::Vector2d origin(std::floor((min_m.x() - margin_m) / resolution_m) * resolution_m,
                               std::floor((min_m.y() - margin_m) / resolution_m) * resolution_m);
  const int cols = static_cast<int>(std::ceil((max_m.x() + margin_m - origin.x()) / resolution_m));
  const int rows = static_cast<int>(std::ceil((max_m.y() + margin_m - origin.y()) / resolution_m));
  return GridGeometry(origin, resolution_m, rows, cols);
}

}  // namespace sonar::core
