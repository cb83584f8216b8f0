#include "sonar/sim/simulator.hpp"

#include <cmath>
#include <utility>

#include "sonar/core/error.hpp"

namespace sonar::sim {

Simulator::Simulator(const SimulatorConfig& config) : config_(config) {}

const core::Observation& Simulator::reset(std::shared_ptr<const Scene> scene,
                                          const core::Pose2& start, int goal_category,
                                          double start_height_m) {
  if (scene != scene_) {
    scene_ = std::move(scene);
    world_ = std::make_unique<CollisionWorld>(*scene_, config_.body);
    renderer_ = config_.render ? std::make_unique<Renderer>(*scene_, config_.renderer) : nullptr;
    body_ = std::make_unique<AgentBody>(*world_, config_.agent);
  }
  if (!body_->reset(start, start_height_m)) {
    throw core::InputError(scene_->name, "start",
                           "the agent's body does not fit at (" +
                               std::to_string(start.position_m.x()) + ", " +
                               std::to_string(start.position_m.y()) + ")");
  }
  start_height_m_ = body_->height();
  stopped_ = false;
  goal_category_ = goal_category;
  path_length_m_ = 0.0;
  collisions_ = 0;
  observation_ = core::Observation{};
  observe();
  return observation_;
}

void Simulator::setRgb(bool on) {
  if (config_.renderer.rgb == on) return;
  config_.renderer.rgb = on;
  scene_.reset();  // the next reset builds a renderer with the new setting
}

const core::Observation& Simulator::step(Action action) {
  if (stopped_) return observation_;
  const Eigen::Vector2d before = body_->pose().position_m;
  const double before_z = body_->height();
  const bool collided = body_->apply(action);
  const Eigen::Vector2d d = body_->pose().position_m - before;
  path_length_m_ += Eigen::Vector3d(d.x(), d.y(), body_->height() - before_z).norm();
  collisions_ += collided ? 1 : 0;
  stopped_ = action == Action::kStop;
  const int step = observation_.step + 1;
  observe();
  observation_.step = step;
  observation_.collided = collided;
  return observation_;
}

void Simulator::observe() {
  const core::Pose2 pose = body_->pose();
  const core::Pose2& start = body_->start();
  // Habitat GPS + compass: displacement and heading in the episode start's frame.
  const Eigen::Vector2d d = pose.position_m - start.position_m;
  const double c = std::cos(start.yaw_rad), s = std::sin(start.yaw_rad);
  observation_.gps_m = {c * d.x() + s * d.y(), -s * d.x() + c * d.y()};
  observation_.compass_rad = body_->relativeYaw();
  observation_.gps_height_m = body_->height() - start_height_m_;
  observation_.goal_category = goal_category_;
  if (renderer_) {
    // Render into the spare buffers, then swap them in: no per-step allocation or copy.
    renderer_->render(pose, frame_, 0, body_->height());
    std::swap(observation_.rgb, frame_.rgb);
    std::swap(observation_.depth, frame_.depth);
    std::swap(observation_.ground_truth, frame_.ground_truth);
  }
}

}  // namespace sonar::sim
