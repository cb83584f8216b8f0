#pragma once

#include <memory>

#include "sonar/core/observation.hpp"
#include "sonar/sim/agent_body.hpp"
#include "sonar/sim/navigability.hpp"
#include "sonar/sim/renderer.hpp"
#include "sonar/sim/scene.hpp"

namespace sonar::sim {

struct SimulatorConfig {
  RendererConfig renderer;
  AgentConfig agent;
  NavigabilityConfig body;
  bool render = true;  ///< Off: observations carry pose and collision only (planning tests).
};

/// The embodied simulator: a scene, the agent's body and its camera.
///
/// reset() places the agent and returns the first observation; step() applies an action and
/// returns the next. Observations hold what Habitat's ObjectNav agent gets (RGB, depth, GPS +
/// compass relative to the episode start, collision) and, in a separate field, the frame's
/// ground-truth ids for the simulated perception backends. The world pose is available via
/// pose() for evaluation only. Not thread-safe; use one Simulator per worker.
class Simulator {
 public:
  explicit Simulator(const SimulatorConfig& config);

  /// Starts an episode in `scene` at `start` (world frame), the feet at `start_height_m` (the
  /// start's floor in a multi-floor house). Reuses the renderer when the scene is the one of
  /// the previous episode. Throws core::InputError when the body does not fit at the start.
  const core::Observation& reset(std::shared_ptr<const Scene> scene, const core::Pose2& start,
                                 int goal_category = -1, double start_height_m = 0.0);
  /// Applies an action. After STOP the episode is over and further steps are ignored.
  const core::Observation& step(Action action);
  /// Whether observations carry an RGB image (RendererConfig::rgb); takes effect at the next
  /// reset. Depth, ground truth and everything else stay the same.
  void setRgb(bool on);

  core::Pose2 pose() const { return body_->pose(); }
  /// Height of the agent's feet [m] and its walking layer (evaluation only, like pose()).
  double height() const { return body_->height(); }
  int layer() const { return body_->layer(); }
  bool stopped() const { return stopped_; }
  int steps() const { return observation_.step; }
  /// Sum of step displacements so far (3-D: a flight's climb counts) [m].
  double pathLength() const { return path_length_m_; }
  int collisions() const { return collisions_; }
  const Scene& scene() const { return *scene_; }
  const CollisionWorld& collisionWorld() const { return *world_; }
  const core::Observation& observation() const { return observation_; }

 private:
  void observe();

  SimulatorConfig config_;
  std::shared_ptr<const Scene> scene_;
  std::unique_ptr<CollisionWorld> world_;
  std::unique_ptr<Renderer> renderer_;
  std::unique_ptr<AgentBody> body_;
  RenderedFrame frame_;
  core::Observation observation_;
  double start_height_m_ = 0.0;  // the feet's height at reset (3-D GPS origin)
  bool stopped_ = false;
  int goal_category_ = -1;
  double path_length_m_ = 0.0;
  int collisions_ = 0;
};

}  // namespace sonar::sim
