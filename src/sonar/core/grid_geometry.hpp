#pragma once

#include <cmath>

#include <Eigen/Core>

namespace sonar::core {

/// Integer cell index: row along +y, col along +x (DESIGN.md §4).
struct CellIndex {
  int row = 0;
  int col = 0;
  bool operator==(const CellIndex& o) const { return row == o.row && col == o.col; }
  bool operator!=(const CellIndex& o) const { return !(*this == o); }
};

/// Geometry shared by every layer of a 2-D grid map: the world position of the
/// lower-left corner of cell (0, 0), the cell size and the number of rows and cols.
/// Layers are Eigen matrices of size rows x cols indexed (row, col).
class GridGeometry {
 public:
  GridGeometry() = default;
  GridGeometry(const Eigen::Vector2d& origin_m, double resolution_m, int rows, int cols);

  const Eigen::Vector2d& origin() const { return origin_m_; }
  /// Cell size [m/cell].
  double resolution() const { return resolution_m_; }
  int rows() const { return rows_; }
  int cols() const { return cols_; }

  /// Cell containing a world x-y position (may lie outside the grid; see contains()).
  /// Inline: the mapping loops call it for every projected pixel and ray step.
  CellIndex index(const Eigen::Vector2d& p_world) const {
    return {static_cast<int>(std::floor((p_world.y() - origin_m_.y()) / resolution_m_)),
            static_cast<int>(std::floor((p_world.x() - origin_m_.x()) / resolution_m_))};
  }
  /// World x-y position of a cell's centre.
  Eigen::Vector2d position(const CellIndex& cell) const {
    return {origin_m_.x() + (cell.col + 0.5) * resolution_m_,
            origin_m_.y() + (cell.row + 0.5) * resolution_m_};
  }
  bool contains(const CellIndex& cell) const {
    return cell.row >= 0 && cell.row < rows_ && cell.col >= 0 && cell.col < cols_;
  }
  /// Row-major linear index of a cell inside the grid.
  int linear(const CellIndex& cell) const { return cell.row * cols_ + cell.col; }
  CellIndex fromLinear(int linear_index) const {
    return {linear_index / cols_, linear_index % cols_};
  }
  int size() const { return rows_ * cols_; }

  /// Smallest grid of the given resolution covering [min, max] plus a margin on every side.
  static GridGeometry covering(const Eigen::Vector2d& min_m, const Eigen::Vector2d& max_m,
                               double resolution_m, double margin_m);

 private:
  Eigen::Vector2d origin_m_ = Eigen::Vector2d::Zero();
  double resolution_m_ = 0.05;
  int rows_ = 0;
  int cols_ = 0;
};

}  // namespace sonar::core
