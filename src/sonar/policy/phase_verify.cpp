// The verify phase: every step the lock is found or refined and checked against the frame; at the
// closest point the map lets the body reach, the agent faces the lock until it shows or is
// rejected.

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include "sonar/policy/sonar_agent.hpp"
#include "sonar/policy/sonar_agent_detail.hpp"

namespace sonar::policy {

using detail::bearingTo;

void SonarAgent::logLock(const std::string& outcome) {
  const Eigen::Vector2d& c = lock_.target->centre_m;
  lock_log_.push_back({{"step", step_},
                       {"x_m", c.x()},
                       {"y_m", c.y()},
                       {"floor_height_m", floors_.empty() ? 0.0 : floorHeight()},
                       {"outcome", outcome}});
}

void SonarAgent::rejectLock(const char* why, double radius_m) {
  ++reject_reasons_[why];
  logLock(why);
  const core::GridGeometry& g = builder_.maps().geometry;
  const int radius = static_cast<int>(std::ceil(radius_m / g.resolution()));
  const core::CellIndex c = g.index(lock_.target->centre_m);
  for (int r = c.row - radius; r <= c.row + radius; ++r) {
    for (int col = c.col - radius; col <= c.col + radius; ++col) {
      if (!g.contains({r, col})) continue;
      if ((g.position({r, col}) - lock_.target->centre_m).norm() <= radius_m)
        rejected_[g.linear({r, col})] = 1;
    }
  }
  ++false_locks_;
  lock_.target.reset();
  lock_.narrow = false;
  lock_.confirmed = false;
  lock_.misses = 0;
  lock_.vlm_sum = 0.0;
  lock_.vlm_frames = 0;
  lock_.band_lo_m = std::numeric_limits<double>::infinity();
  lock_.band_hi_m = -std::numeric_limits<double>::infinity();
  lock_.standoff = false;
  explore_.goal.reset();
}

void SonarAgent::rejectLockByVlm() {
  rejectLock("the VLM does not see it", config_.vlm_reject_radius_m > 0.0
                                            ? config_.vlm_reject_radius_m
                                            : config_.reject_radius_m);
}

bool SonarAgent::vlmDoubtsLock(int frames) const {
  return config_.vlm_verify_min_score >= 0.0 && lock_.vlm_frames >= std::max(1, frames) &&
         lock_.vlm_sum < config_.vlm_verify_min_score * lock_.vlm_frames;
}

double SonarAgent::lockViewDistance() const {
  if (!config_.vertical_view_check || !(lock_.band_lo_m <= lock_.band_hi_m)) return 0.0;
  const auto k = core::CameraIntrinsics::fromConfig(config_.map.camera);
  const double t = 0.97 * k.cy / k.fy;  // tan of half the vertical FOV, less a margin
  const double h = config_.map.camera.height_m;
  // Some of the band inside the frame: kViewBandM of it, or half where it is less tall.
  constexpr double kViewBandM = 0.05;
  const double inside = std::min(kViewBandM, 0.5 * (lock_.band_hi_m - lock_.band_lo_m));
  return std::max({0.0, (lock_.band_lo_m + inside - h) / t, (h - lock_.band_hi_m + inside) / t});
}

bool SonarAgent::lockOutOfVerticalView(double distance_m) const {
  return distance_m < lockViewDistance();
}

bool SonarAgent::vlmKeepsLock() const {
  return config_.vlm_keep_min_score >= 0.0 && vlm_score_ &&
         *vlm_score_ >= config_.vlm_keep_min_score;
}

void SonarAgent::adoptLock(TargetLock found) {
  const bool moved = !lock_.target || (found.centre_m - lock_.target->centre_m).norm() > 1.0;
  if (!lock_.target) {
    ++locks_;
    lock_.acquired_step = step_;
    if (first_lock_step_ < 0) first_lock_step_ = step_;
    explore_.goal.reset();
  }
  if (moved) {
    lock_.narrow = false;
    lock_.confirmed = false;
    lock_.misses = 0;
    lock_.best_cost = std::numeric_limits<float>::infinity();
    lock_.best_step = step_;
    lock_.vlm_sum = 0.0;
    lock_.vlm_frames = 0;
    lock_.band_lo_m = std::numeric_limits<double>::infinity();
    lock_.band_hi_m = -std::numeric_limits<double>::infinity();
    lock_.standoff = false;
  }
  lock_.target = std::move(found);
}

std::optional<TargetLock> SonarAgent::firstDetection(const StepContext& ctx) const {
  const core::Detection* best = nullptr;
  for (const core::Detection& d : ctx.det.detections) {
    if (d.label != target_ || d.confidence < config_.first_detection_confidence) continue;
    if (!best || d.confidence > best->confidence) best = &d;
  }
  if (!best || ctx.obs.depth.empty()) return std::nullopt;
  // The mask's pixels near its median depth: a mask bleeding onto the wall behind does not
  // drag the goal there.
  const core::Detection& d = *best;
  std::vector<std::pair<float, std::pair<int, int>>> pixels;
  const core::ImageF32& depth = ctx.obs.depth;
  for (int r = std::max(0, d.box.y0); r < std::min(d.box.y1, depth.height); r += 2) {
    for (int c = std::max(0, d.box.x0); c < std::min(d.box.x1, depth.width); c += 2) {
      if (d.covers(r, c)) pixels.push_back({depth.at(r, c), {r, c}});
    }
  }
  if (pixels.empty()) return std::nullopt;
  std::nth_element(pixels.begin(), pixels.begin() + pixels.size() / 2, pixels.end());
  const float median = pixels[pixels.size() / 2].first;
  const core::GridGeometry& g = builder_.maps().geometry;
  TargetLock lock;
  lock.confidence = d.confidence;
  const mapping::FrameProjection frame = builder_.projection(ctx.obs, ctx.pose);
  for (const auto& [d_m, rc] : pixels) {
    if (std::abs(d_m - median) > 0.5f) continue;
    core::CellIndex cell;
    double height = 0.0;
    if (!frame.project(depth, rc.first, rc.second, cell, height)) continue;
    lock.cells_m.push_back(g.position(cell));
    lock.centre_m += lock.cells_m.back();
  }
  if (lock.cells_m.empty()) return std::nullopt;
  lock.centre_m /= static_cast<double>(lock.cells_m.size());
  lock.peak = g.index(lock.centre_m);
  if (rejected_[g.linear(lock.peak)]) return std::nullopt;
  return lock;
}

void SonarAgent::trackLock(const StepContext& ctx) {
  lock_.seen_now = false;
  if (firstDetectionTargeting()) {
    // FBE: the first detection is the goal until it is reached or given up; never verified.
    if (!lock_.target) {
      if (auto found = firstDetection(ctx)) adoptLock(std::move(*found));
    }
    return;
  }
  const auto [lo, hi] = builder_.touchedBounds();
  if (auto found = locker_.find(builder_.maps(), target_, lo, hi, rejected_))
    adoptLock(std::move(*found));
  if (!lock_.target) return;

  // Near the lock, the target must show up in the frame where the lock is.
  const core::Pose2& pose = ctx.pose;
  const double distance = (lock_.target->centre_m - pose.position_m).norm();
  const auto k = core::CameraIntrinsics::fromConfig(config_.map.camera);
  const double bearing = bearingTo(pose, lock_.target->centre_m);
  const double tolerance = core::degToRad(config_.verify_bearing_deg);
  bool shows = false;
  for (const core::Detection& d : ctx.det.detections) {
    if (d.label != target_ || d.confidence < config_.verify_confidence) continue;
    // Bearings of the box edges (left of the image centre is positive).
    const double left = std::atan((k.cx - d.box.x0) / k.fx);
    const double right = std::atan((k.cx - d.box.x1) / k.fx);
    if (bearing <= left + tolerance && bearing >= right - tolerance) {
      shows = true;
      // The heights its box spans at the lock's distance (rows grow downwards).
      const double h = config_.map.camera.height_m;
      lock_.band_hi_m = std::max(lock_.band_hi_m, h + distance * (k.cy - d.box.y0) / k.fy);
      lock_.band_lo_m = std::min(lock_.band_lo_m, h + distance * (k.cy - d.box.y1) / k.fy);
      break;
    }
  }
  // The VLM's word on the frames that show it, from farther than the detector's check.
  if (shows && vlm_score_ && distance <= config_.vlm_verify_distance_m) {
    lock_.vlm_sum += *vlm_score_;
    ++lock_.vlm_frames;
    if (vlmDoubtsLock(config_.vlm_verify_frames)) {
      rejectLockByVlm();
      return;
    }
  }
  if (distance > config_.verify_distance_m) return;
  if (shows) {
    lock_.confirmed = true;
    lock_.seen_now = true;
    lock_.misses = 0;
    return;
  }
  if (lock_.confirmed || distance < config_.verify_min_distance_m) return;
  const double half_fov = 0.5 * core::degToRad(config_.map.camera.hfov_deg) - tolerance / 2;
  const core::Observation& obs = ctx.obs;
  if (std::abs(bearing) > half_fov || obs.depth.empty()) return;
  // Counts as a miss only if the line of sight to the lock is open: the depth column toward
  // it reaches at least as far as the lock (less a margin).
  const int col =
      std::clamp(static_cast<int>(k.cx - k.fx * std::tan(bearing)), 0, obs.depth.width - 1);
  float reach = 0.0f;
  for (int row = 0; row < obs.depth.height; row += 4)
    reach = std::max(reach, obs.depth.at(row, col));
  if (reach + 0.3 < distance * std::cos(bearing)) return;
  if (vlmKeepsLock() || lockOutOfVerticalView(distance)) return;
  if (++lock_.misses >= config_.false_lock_misses) rejectLock("not seen when approached");
}

std::optional<core::Action> SonarAgent::verifyFromClosestPoint(const StepContext& ctx,
                                                               double distance_m) {
  // As close as the map lets the body get: stop on a lock in view if that is near enough to be
  // a view point, else face the lock so that the frame decides.
  const double bearing = bearingTo(ctx.pose, lock_.target->centre_m);
  const core::Action face = bearing > 0.0 ? core::Action::kTurnLeft : core::Action::kTurnRight;
  if (firstDetectionTargeting()) return stop(Phase::kVerify, "closest_reachable_point");
  if (distance_m > config_.closest_point_max_distance_m) {
    if (approachOnNarrowMap()) return in(Phase::kRecover, face);  // the finer map, next step
    rejectLock("no navigable point near enough");
    return std::nullopt;
  }
  // Seen now; or (vlm_stop_at_closest_point) confirmed before by the detector and the VLM sees
  // the target in this frame.
  const bool facing = std::abs(bearing) < 0.5 * core::degToRad(config_.map.camera.hfov_deg);
  const bool vlm_sees =
      config_.vlm_stop_at_closest_point && lock_.confirmed && facing && vlmKeepsLock();
  if (lock_.seen_now || vlm_sees) {
    if (vlmDoubtsLock(1)) {
      rejectLockByVlm();
      return std::nullopt;
    }
    return stop(Phase::kVerify,
                lock_.seen_now ? "closest_reachable_point" : "closest_point_vlm_sees_it");
  }
  if (facing && !vlmKeepsLock() && ++lock_.misses >= config_.false_lock_misses) {
    // Facing it from here and not seeing it: no view point here, or no object. Up close a
    // high or low object leaves the frame: one more look from farther, if the map has a place.
    if (!lock_.standoff && config_.standoff_view_m > 0.0 && standoffGoal(ctx.reach)) {
      lock_.standoff = true;
      lock_.misses = 0;
      lock_.best_cost = std::numeric_limits<float>::infinity();
      lock_.best_step = step_;
      return in(Phase::kVerify, face);
    }
    rejectLock("not visible from the closest point");
    return std::nullopt;
  }
  return in(Phase::kVerify, face);
}

}  // namespace sonar::policy
