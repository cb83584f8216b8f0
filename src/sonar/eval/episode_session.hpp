#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "sonar/core/action.hpp"
#include "sonar/core/observation.hpp"
#include "sonar/eval/dataset.hpp"
#include "sonar/eval/metrics.hpp"
#include "sonar/sim/geodesic.hpp"
#include "sonar/sim/navigability.hpp"
#include "sonar/sim/simulator.hpp"

namespace sonar::eval {

/// A scene, its navigability grid and the goal distance fields its episodes need, shared by
/// the workers (fields are built on first use).
struct SceneAssets {
  std::shared_ptr<const sim::Scene> scene;
  std::unique_ptr<sim::LayeredNav> nav;  ///< Every walking layer (one: a one-floor house).
  std::map<int, int> label_of_object;    ///< object id -> label id
  std::mutex mutex;
  std::map<std::string, std::unique_ptr<sim::GeodesicField>> fields;  ///< by category
};

/// The floor of a house at a height (the nearest floor's index).
int floorAt(const sim::Scene& scene, double height_m);

/// A logged lock within this of a goal object's footprint (x-y, on the lock's floor) was at
/// the goal; a view point stands within ObjectNav's 1 m success radius of the object.
constexpr double kLockAtGoalM = 1.0;

/// Checks an agent's logged locks against the house: each entry of `lock_log` (episode info of
/// agents that log their locks: "x_m", "y_m" in the agent's map frame, which is the start pose's,
/// "floor_height_m" over the start's floor, and "outcome") is at the goal when within
/// kLockAtGoalM of an object of the episode's category on that floor. Counts by outcome:
/// {"<outcome>": {"at_goal": n, "elsewhere": n}}. Entries without those fields are skipped.
/// With `at_view_point` (step -> the agent stood where a STOP succeeds), an entry whose "step"
/// it holds for is also counted as "from_view_point": a rejection there gave up a success.
/// Evaluation only: it reads the house's objects, which no agent sees.
nlohmann::json lockAnatomy(const nlohmann::json& lock_log, const sim::Scene& scene,
                           const Episode& episode,
                           const std::function<bool(int)>& at_view_point = {});

/// The scenes of a dataset, each loaded once (thread-safe). Throws core::InputError for a
/// scene that cannot be read.
class SceneCache {
 public:
  SceneCache(const EpisodeDataset& dataset, const sim::NavigabilityConfig& nav)
      : dataset_(dataset), nav_(nav) {}
  SceneAssets& get(const Episode& episode);
  /// Geodesic distance to the episode's view points, built once per scene and category.
  const sim::GeodesicField& field(SceneAssets& assets, const Episode& episode);

 private:
  const EpisodeDataset& dataset_;
  sim::NavigabilityConfig nav_;
  std::mutex mutex_;
  std::map<std::string, std::unique_ptr<SceneAssets>> assets_;
};

/// How an episode is played and judged (the runner's settings of the same names).
struct EpisodeRules {
  std::uint64_t seed = 0;            ///< Run seed, mixed with the episode id (episodeSeed()).
  int max_steps = 500;               ///< Habitat ObjectNav step limit.
  int target_seen_min_pixels = 200;  ///< A goal object "seen" when it covers this many pixels.
  int stuck_window_steps = 100;      ///< Timed-out episodes that moved less than
  double stuck_radius_m = 0.5;       ///< this far over the last window count as "stuck".
};

/// One episode as the evaluation runner plays it, for whoever picks the actions: the runner's
/// worker, or a Python loop (docs/python.md). The constructor resets the simulator at the
/// episode's start; step() applies an action; result() is the line `sonar eval` writes for the
/// same actions. Ground truth (goal distances, what the frame shows) stays in here.
class EpisodeSession {
 public:
  EpisodeSession(const Episode& episode, SceneCache& cache, sim::Simulator& simulator,
                 const EpisodeRules& rules);

  const Episode& episode() const { return episode_; }
  /// The goal category's label id: what the agent is reset with.
  int goal() const { return goal_; }
  /// The agent's seed for this episode (episodeSeed of the run seed and the episode id).
  std::uint64_t agentSeed() const;
  const core::Observation& observation() const { return *observation_; }
  const SceneAssets& assets() const { return assets_; }
  /// Geodesic distance to the episode's view points (what the oracle may read).
  const sim::GeodesicField& goalDistance() const { return field_; }
  /// STOP was taken or the step limit reached; later steps are ignored.
  bool done() const { return stopped_ || steps_ >= rules_.max_steps; }
  void step(core::Action action);
  /// Every position of the agent so far, the start first.
  const std::vector<Eigen::Vector2d>& trail() const { return trail_; }
  /// The episode's result so far (a timeout while not done), with the agent's `agent_info`.
  EpisodeResult result(const nlohmann::json& agent_info) const;

 private:
  bool showsGoal(const core::Observation& observation) const;

  const Episode& episode_;
  SceneAssets& assets_;
  const sim::GeodesicField& field_;
  sim::Simulator& simulator_;
  EpisodeRules rules_;
  int goal_ = -1;
  core::Pose2 start_;
  int start_layer_ = 0;
  const core::Observation* observation_ = nullptr;
  std::vector<Eigen::Vector2d> trail_;
  std::vector<int> trail_layers_;  ///< The walking layer of each trail position.
  bool seen_ = false, stopped_ = false;
  int steps_ = 0;
};

}  // namespace sonar::eval
