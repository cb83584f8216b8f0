#include "sonar/core/geometry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace sonar::core {

Eigen::Vector3d OrientedBox::toLocal(const Eigen::Vector3d& p_world) const {
  const double c = std::cos(yaw_rad), s = std::sin(yaw_rad);
  const Eigen::Vector3d d = p_world - center;
  return {c * d.x() + s * d.y(), -s * d.x() + c * d.y(), d.z()};
}

std::array<Eigen::Vector2d, 4> OrientedBox::footprint() const {
  const double c = std::cos(yaw_rad), s = std::sin(yaw_rad);
  const Eigen::Vector2d ax(c * half_size.x(), s * half_size.x());
  const Eigen::Vector2d ay(-s * half_size.y(), c * half_size.y());
  const Eigen::Vector2d o = center.head<2>();
  return {o - ax - ay, o + ax - ay, o + ax + ay, o - ax + ay};
}

double OrientedBox::footprintDistance(const Eigen::Vector2d& p_world) const {
  const Eigen::Vector3d local = toLocal({p_world.x(), p_world.y(), center.z()});
  const double dx = std::max(std::abs(local.x()) - half_size.x(), 0.0);
  const double dy = std::max(std::abs(local.y()) - half_size.y(), 0.0);
  return std::hypot(dx, dy);
}

std::pair<Eigen::Vector2d, Eigen::Vector2d> OrientedBox::footprintBounds() const {
  const double c = std::abs(std::cos(yaw_rad)), s = std::abs(std::sin(yaw_rad));
  const Eigen::Vector2d ext(c * half_size.x() + s * half_size.y(),
                            s * half_size.x() + c * half_size.y());
  return {center.head<2>() - ext, center.head<2>() + ext};
}

std::optional<double> OrientedBox::segmentEntry(const Eigen::Vector3d& a,
                                                const Eigen::Vector3d& b) const {
  const Eigen::Vector3d la = toLocal(a);
  const Eigen::Vector3d d = toLocal(b) - la;
  double t0 = 0.0, t1 = 1.0;
  for (int k = 0; k < 3; ++k) {
    const double h = half_size[k];
    if (std::abs(d[k]) < 1e-15) {
      if (la[k] < -h || la[k] > h) return std::nullopt;
      continue;
    }
    double ta = (-h - la[k]) / d[k];
    double tb = (h - la[k]) / d[k];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return std::nullopt;
  }
  return t0;
}

bool footprintsOverlap(const OrientedBox& a, const OrientedBox& b, double margin_m) {
  // Separating axis theorem on the two rectangles' edge normals.
  const auto fa = a.footprint();
  const auto fb = b.footprint();
  for (const OrientedBox* box : {&a, &b}) {
    const double c = std::cos(box->yaw_rad), s = std::sin(box->yaw_rad);
    for (const Eigen::Vector2d& axis : {Eigen::Vector2d(c, s), Eigen::Vector2d(-s, c)}) {
      double amin = std::numeric_limits<double>::infinity(), amax = -amin;
      double bmin = amin, bmax = -amin;
      for (const auto& p : fa) {
        amin = std::min(amin, p.dot(axis));
        amax = std::max(amax, p.dot(axis));
      }
      for (const auto& p : fb) {
        bmin = std::min(bmin, p.dot(axis));
        bmax = std::max(bmax, p.dot(axis));
      }
      if (amax + margin_m <= bmin || bmax + margin_m <= amin) return false;
    }
  }
  return true;
}

bool boxesOverlap(const OrientedBox& a, const OrientedBox& b, double margin_m) {
  if (a.zMax() + margin_m <= b.zMin() || b.zMax() + margin_m <= a.zMin()) return false;
  return footprintsOverlap(a, b, margin_m);
}

double polygonArea(const std::vector<Eigen::Vector2d>& polygon) {
  double twice = 0.0;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const auto& p = polygon[i];
    const auto& q = polygon[(i + 1) % polygon.size()];
    twice += p.x() * q.y() - q.x() * p.y();
  }
  return 0.5 * twice;
}

bool pointInPolygon(const std::vector<Eigen::Vector2d>& polygon, const Eigen::Vector2d& p) {
  bool inside = false;
  for (std::size_t i = 0, j = polygon.size() - 1; i < polygon.size(); j = i++) {
    const auto& a = polygon[i];
    const auto& b = polygon[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) &&
        p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x()) {
      inside = !inside;
    }
  }
  return inside;
}

double pointSegmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                            const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm();
}

double wrapAngle(double angle_rad) {
  double a = std::remainder(angle_rad, 2.0 * M_PI);
  if (a <= -M_PI) a += 2.0 * M_PI;
  return a;
}

}  // namespace sonar::core
