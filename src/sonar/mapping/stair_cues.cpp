#include "sonar/mapping/stair_cues.hpp"

#include <algorithm>
#include <cmath>

namespace sonar::mapping {

namespace {

struct Sample {
  Eigen::Vector2d p = Eigen::Vector2d::Zero();
  double t = 0.0;  // horizontal distance from the camera [m]
  double h = 0.0;  // height above the floor [m]
};

/// One image column, bottom to top: the floor, then perhaps a rising run or a drop.
class ColumnScan {
 public:
  ColumnScan(const StairCueConfig& config, StairCues& out) : c_(config), out_(out) {}

  /// Called before each sample: whether it is the column's first usable one.
  void next(bool first) { first_ = first; }
  void floor(const Sample& s) {
    finishRun();
    floor_ = s;
    after_floor_ = true;
  }
  /// A sample that is not the floor, or none (clipped): it ends a run or the floor.
  void other() {
    finishRun();
    after_floor_ = false;
  }
  /// `level` is where this sample's ray would have met a level floor: when the column's first
  /// usable sample already drops (the body stands at the edge, too near for the floor before
  /// it to show), the edge lies before that point and is put there.
  void drop(const Eigen::Vector2d& camera, const Sample& level) {
    const Sample* edge = after_floor_ ? &floor_ : first_ ? &level : nullptr;
    if (edge && !edge_done_ && edge->t <= c_.max_edge_range_m && edge->t > 1e-6) {
      out_.drops.push_back({edge->p, (edge->p - camera) / edge->t});
      edge_done_ = true;
    }
    other();
  }
  void above(const Sample& s) {
    if (!run_) {
      // A flight starts from the floor, or at the column's first usable sample when the body
      // stands so near its foot (or on its landing) that no floor shows before it.
      if (first_ && s.h <= c_.max_first_m) {
        floor_ = s;
        // On the first riser (a step high at most) the floor is just before it: the run is
        // measured from the floor, as a run that left it in view.
        if (s.h <= c_.max_step_m) floor_.h = 0.0;
        after_floor_ = true;
      }
      if (!after_floor_ || s.t - floor_.t > c_.max_step_m) return other();
      run_ = true;
      run_start_t_ = floor_.t;
      run_start_h_ = floor_.h;
      last_ = floor_;
      rise_from_ = level_from_ = floor_;
      max_h_ = 0.0;
      risers_ = 0;
      counted_ = false;
      step_base_h_ = floor_.h;
      points_.clear();
    }
    const bool continues = s.h >= last_.h - 0.05 && s.t >= last_.t - 0.05 &&
                           s.t - last_.t <= c_.max_step_m && s.h - last_.h <= c_.max_step_m;
    if (!continues) return other();
    // Steps alternate short rises and short treads: a face that rises straight up more than a
    // riser (a wall, a headboard, a cabinet's front) or a level run longer than a tread (a bed's
    // top) is not a flight, wherever it starts.
    if (s.t - rise_from_.t > 0.05) rise_from_ = s;
    if (std::abs(s.h - level_from_.h) > 0.03) level_from_ = s;
    if (s.h - rise_from_.h > c_.max_riser_m || s.t - level_from_.t > c_.max_tread_m) {
      points_.clear();
      return other();
    }
    if (s.h - run_start_h_ > c_.slope_check_m) {
      const double run = s.t - run_start_t_;
      const double slope = (s.h - run_start_h_) / (run + c_.slope_offset_m);
      if (slope > c_.max_slope) {
        points_.clear();  // a wall or furniture face: nothing here is a flight
        return other();
      }
      if (slope < c_.min_slope) return other();
    }
    // A rise of more than min_riser_m after a tread (or after a jump along the run to the next
    // riser, seen from below) is a new riser.
    if (s.t - last_.t > 0.05) {
      step_base_h_ = s.h;
      counted_ = false;
    } else if (!counted_ && s.h - step_base_h_ > c_.min_riser_m) {
      ++risers_;
      counted_ = true;
    }
    points_.push_back(s);
    max_h_ = std::max(max_h_, s.h);
    last_ = s;
    after_floor_ = false;
  }
  void finishRun() {
    if (run_ && max_h_ - run_start_h_ >= c_.min_rise_m && risers_ >= c_.min_risers) {
      for (const Sample& s : points_) out_.rising.push_back({s.p, s.h});
    }
    run_ = false;
    points_.clear();
  }

 private:
  const StairCueConfig& c_;
  StairCues& out_;
  Sample floor_;
  bool after_floor_ = false;
  bool first_ = false;
  bool edge_done_ = false;
  bool run_ = false;
  double run_start_t_ = 0.0, run_start_h_ = 0.0, max_h_ = 0.0;
  int risers_ = 0;
  bool counted_ = false;      // the current step's riser is counted
  double step_base_h_ = 0.0;  // height where the current step's tread ended
  Sample last_;
  Sample rise_from_, level_from_;  // where the current rise and the current level part began
  std::vector<Sample> points_;
};

}  // namespace

StairCues detectStairCues(const core::ImageF32& depth, const FrameProjection& projection,
                          const StairCueConfig& config) {
  StairCues out;
  const int stride = std::max(1, config.stride_px);
  const Eigen::Vector2d camera = projection.position();
  const double far = projection.maxDepth();
  for (int col = stride / 2; col < depth.width; col += stride) {
    ColumnScan scan(config, out);
    bool first = true;
    for (int row = depth.height - 1 - stride / 2; row >= 0; row -= stride) {
      const double d = depth.at(row, col);
      scan.next(first);
      // Where a level floor would be seen in this row (for an edge the body stands at).
      Sample level;
      if (projection.floorDepth(row) < far) {
        level.p = projection.point(projection.floorDepth(row), col);
        level.t = (level.p - camera).norm();
      }
      if (!projection.usable(d)) {
        // Readings clipped at the near range below everything else say nothing yet.
        const bool near_clip = projection.usable(d, true);
        if (!near_clip) first = false;
        const bool far_clip = d >= far - 1e-4;
        if (far_clip && projection.floorDepth(row) < far - config.floor_margin_m) {
          scan.drop(camera, level);
        } else if (!(first && near_clip)) {
          scan.other();
        }
        continue;
      }
      first = false;
      Sample s;
      s.p = projection.point(d, col);
      s.t = (s.p - camera).norm();
      s.h = projection.height(d, row);
      if (std::abs(s.h) <= config.floor_tolerance_m) {
        scan.floor(s);
      } else if (s.h < -config.drop_m) {
        scan.drop(camera, level);
      } else if (s.h < 0.0) {
        scan.other();
      } else {
        scan.above(s);
      }
    }
    scan.finishRun();
  }
  return out;
}

}  // namespace sonar::mapping
