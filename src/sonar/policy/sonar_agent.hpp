#pragma once

#include <array>
#include <deque>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "sonar/mapping/fusion_map_builder.hpp"
#include "sonar/perception/detector.hpp"
#include "sonar/planning/grid_planner.hpp"
#include "sonar/planning/local_planner.hpp"
#include "sonar/policy/agent.hpp"
#include "sonar/policy/dar_scorer.hpp"
#include "sonar/policy/floor_exits.hpp"
#include "sonar/policy/navigation_map.hpp"
#include "sonar/policy/target_locker.hpp"

namespace sonar::prediction {
class TargetPredictor;
}

namespace sonar::policy {

/// How exploration goals are chosen when no target is locked.
enum class Exploration {
  kDar,              ///< SONAR: arg max of DAR over reachable frontier cells.
  kNearestFrontier,  ///< Baseline: the frontier cell with the smallest path cost.
};

/// How the target is found and when the agent stops at it.
enum class Targeting {
  kFusedLock,       ///< SONAR: locks from the fused semantic maps, verified in the frame.
  kFirstDetection,  ///< FBE baseline: the first detection of the target above a confidence is
                    ///< the goal; no semantic maps, no verification, STOP on arrival.
};

/// When the usual planning map leaves no frontier reachable, the agent tries once more on a
/// finer, tighter one before giving up: a gap that the 10 cm cells and their inflation close
/// (a 0.5 m squeeze between a bed and a wardrobe) can still fit the body. Kept for the rest of
/// the episode once switched on.
struct NarrowPassageConfig {
  bool enabled = true;
  int cells_per_planning_cell = 1;  ///< 1 x 5 cm planning cells.
  double clearance_margin_m = 0.0;  ///< The local planner's depth check beyond the body.
};

/// Floors (docs/agent.md, "Floors"): the agent reads its height from a 3-D GPS, keeps one set
/// of fusion maps per floor and takes stairs it recognised from depth as exits to another
/// floor. Components::floors off: one map, height ignored.
struct FloorChangeConfig {
  mapping::StairCueConfig cues;
  FloorExitConfig exits;
  double on_floor_m = 0.1;      ///< Within this of the floor's height the maps are updated.
  double same_floor_m = 1.0;    ///< An arrival this close to a known floor's height is that floor.
  double arrival_rise_m = 1.0;  ///< A level step this far above or below the start: arrived.
  /// The rule for changing floor: an exit to a floor not visited yet competes with the chosen
  /// frontier at its path cost plus this [m]; with no frontier left the cheapest exit is taken.
  /// An exit back to a visited floor is taken only then, and never to a floor left with nothing
  /// to explore; exits that led nowhere are not taken again.
  double exit_cost_m = 8.0;
  bool exit_against_nearest = false;
  double entry_reached_m = 0.35;      ///< At the exit's entry this close, the stairs are walked.
  int leave_steps = 24;               ///< Walking steps to leave the floor, else the exit is false.
  int max_walk_steps = 60;            ///< A flight not finished in this many steps is given up.
  double lead_m = 2.0;                ///< The walk heads for the flight's axis this far ahead.
  double failed_exit_radius_m = 1.0;  ///< Exits this close to a false one are not taken again.
  /// An exit this close to a flight walked before (anywhere between where its walk started and
  /// where it arrived) is that flight, seen again from elsewhere: it leads where that one did.
  double walked_flight_radius_m = 1.5;
};

/// Everything tunable in the agent. Distances in the map frame [m], counts in steps.
struct SonarAgentConfig {
  mapping::FusionMapConfig map;
  NavigationMapConfig navigation;
  planning::GreedyLocalPlannerConfig local_planner;
  NarrowPassageConfig narrow;
  DarConfig dar;
  TargetLockerConfig lock;
  Components components;
  FloorChangeConfig floors;
  Exploration exploration = Exploration::kDar;
  Targeting targeting = Targeting::kFusedLock;
  /// kFirstDetection: a detection of the target at least this confident becomes the goal (the
  /// threshold of the published FBE baselines).
  double first_detection_confidence = 0.4;

  int initial_spin_turns = 12;       ///< Look around once (30° x 12) before planning.
  int rechoose_interval_steps = 20;  ///< Re-run the frontier choice at least this often.
  /// The interval re-choice scores DAR with the weights the current goal was chosen with (the
  /// SCI of that frame), so that it follows the maps and the prediction, not the SCI of
  /// whatever the agent faces at the moment; false: this frame's SCI, like every other choice.
  bool rechoose_keeps_weights = false;
  /// At an interval re-choice the current goal's frontier cells (those within
  /// blacklist_radius_m of it) have this added to their DAR score, so another frontier replaces
  /// it only when it scores more than this much higher: against a "shuttle" between two
  /// frontiers whose scores take turns. 0: the plain arg max. Not in the paper.
  double rechoose_margin = 0.0;
  /// DAR's weights come from the mean SCI of the last this many frames. 1: this frame's SCI,
  /// as in the paper; the SCI of one frame swings with where the agent looks (0.0 to 0.99 a
  /// few steps apart), and with it the choice between a near and a far frontier. Not in the
  /// paper.
  int sci_window_steps = 1;
  /// The TPM reads the multi-object map without the target's cells that a rejected lock covers
  /// (the agent went to see and found no target there), so that the prediction does not keep
  /// pointing at a look-alike already given up. Not in the paper (docs/agent.md, DAR).
  bool tpm_ignores_rejected = false;
  /// Look around again (initial_spin_turns turns in place) on reaching a frontier goal once the
  /// agent has walked this far since it last did. A turn adds a step but no path length (all
  /// that SPL counts). 0: only at the start and on a new floor, as in the paper.
  double look_around_every_m = 0.0;
  /// With look_around_every_m: > 0, turn only as far as needed, left or right, whichever is
  /// fewer turns, to face every 30° sector beyond the three in the frame that holds at least
  /// this much unseen floor [m²] within look_around_range_m along rays the map leaves open, and
  /// not at all where none does; 0: the whole turn.
  double look_around_min_unseen_m2 = 0.0;
  double look_around_range_m = 3.0;
  double goal_reached_m = 0.5;          ///< An exploration goal this close is reached.
  double still_frontier_m = 0.3;        ///< A goal with no frontier cell this close is stale.
  double waypoint_distance_m = 1.0;     ///< Paper §3.5: the local target 1 m along the path.
  int goal_failures_to_blacklist = 2;   ///< Planning failures before a goal is blacklisted.
  double blacklist_radius_m = 0.5;      ///< Frontier cells this close to a blacklisted goal drop.
  int no_progress_steps = 30;           ///< No approach to the goal in this many steps: a failure.
  int max_approach_steps = 150;         ///< A lock not reached in this many steps is rejected.
  int no_frontier_patience_steps = 12;  ///< Turn in place this long before giving up (STOP).
  /// With nothing left to explore and no lock, the best remaining CMap_fusion cell at least this
  /// confident is approached and verified like a lock before giving up; negative: never.
  double endgame_min_confidence = 0.0;

  double stop_distance_m = 0.8;  ///< STOP when the lock's cells are this close and in view.
  double closest_point_max_distance_m = 1.0;  ///< At the closest reachable point, stop only
                                              ///< this near the lock; farther, reject it.
  double verify_distance_m = 2.0;      ///< Within this range the target must show in the frame:
  double verify_confidence = 0.65;     ///< a detection of the target at this confidence ...
  double verify_bearing_deg = 10.0;    ///< ... whose box spans the lock's bearing (+- this);
  int false_lock_misses = 3;           ///< this many in-view frames without one reject it
  double verify_min_distance_m = 1.0;  ///< (frames nearer than this, where a low object can
                                       ///< be under the view, do not count).
  double reject_radius_m = 0.75;       ///< Cells this close to a rejected lock never lock again.
  /// The same for a lock the VLM rejects (it looked at the object and said no: the rest of a
  /// long look-alike, a sofa seen as a bed, is no better); 0: reject_radius_m.
  double vlm_reject_radius_m = 0.0;
  /// The VLM's word on a lock (value-map agents only: the VM component calls the VLM every
  /// frame). Over the frames in which the detector shows the target at the lock (a detection
  /// at verify_confidence whose box spans its bearing) from within vlm_verify_distance_m, the
  /// mean VLM score must reach this, or the lock is rejected: after vlm_verify_frames such
  /// frames, or at the STOP. Negative: the VLM is not asked.
  double vlm_verify_min_score = 0.5;
  int vlm_verify_frames = 2;
  double vlm_verify_distance_m = 5.0;
  /// The VLM's word for a lock: a frame that counts as a miss (the lock in view, its line of
  /// sight open, no detection of the target at it) does not count while the VLM scores that
  /// frame at least this. The detector misses real objects (recall, a box beside the lock's
  /// bearing); the VLM sees the target in the frame. Negative: every miss counts. Chosen on
  /// `dev_hard` in stop 32 (docs/results.md).
  double vlm_keep_min_score = 0.5;
  /// The `frontier` baseline asks no VLM (it has no value map to fill), so it goes without the
  /// two checks above. On: it asks the VLM every frame for them too (the value map it fills is
  /// not read), so that `frontier` and `sonar` differ in the exploration choice alone. Not a
  /// component of the paper; off by default (docs/results.md, stop 40).
  bool nearest_frontier_vlm_checks = false;
  /// At the closest reachable point, facing the lock: a lock the detector confirmed before
  /// (from within verify range) that the VLM scores at vlm_keep_min_score in this frame is
  /// stopped at, rather than faced until the no-progress rule gives it up. Tried on `dev_hard`
  /// in stop 32 (docs/results.md), not kept.
  bool vlm_stop_at_closest_point = false;
  /// The frame cannot show what lies above or below it (a picture or a wall cabinet from under
  /// it, a cushion from beside it), and a view point is where it can. The heights at which the
  /// target showed at the lock (its boxes' top and bottom rows at the lock's distance) are kept:
  /// the approach heads for the nearest reachable point from which that band is in the frame
  /// (not nearer than that), and on the way a frame without the target, from where the band
  /// lies wholly above or below the frame, is no miss.
  bool vertical_view_check = false;
  /// A lock not visible from the closest reachable point gets a second look, from a reachable
  /// point this far (+- 0.1 m) from its centre, before it is rejected: up close the frame shows
  /// none of a picture high on a wall or of a low stool, from a metre it can. 0: no second look.
  double standoff_view_m = 0.0;
};

/// The phases of an episode (docs/agent.md, "Phases"). Each step one of them chooses the action,
/// asked in this order: a lock is approached, or verified from the closest point the map lets
/// the body reach; else the agent looks around (the first steps) or explores; with nothing
/// reachable left it recovers on the narrow-passage map, then plays the end game.
enum class Phase {
  kLookAround,   ///< The initial turn in place.
  kApproach,     ///< Path to a locked target; STOP in range with the target in the frame.
  kVerify,       ///< At the closest reachable point: face the lock until it shows or is rejected.
  kExplore,      ///< Path to a frontier goal (DAR or nearest).
  kRecover,      ///< Switching to the narrow-passage map (for the episode or for a lock).
  kEndGame,      ///< Nothing left to explore: second chance, weaker evidence, then STOP.
  kChangeFloor,  ///< Path to a stair exit, then up or down the flight to another floor.
};
inline constexpr int kNumPhases = 7;
/// "look_around", "approach", "verify", "explore", "recover", "end_game", "change_floor".
const char* phaseName(Phase phase);

/// What the agent did in the last step, for panels, benchmarks and tests.
struct StepTrace {
  core::Action action = core::Action::kStop;
  Phase phase = Phase::kLookAround;  ///< The phase that chose the action.
  mapping::MapUpdateInfo map;
  DarWeights weights;
  bool locked = false;
  bool lock_confirmed = false;
  std::optional<TargetLock> lock;
  std::optional<Eigen::Vector2d> goal_m;  ///< Exploration goal or the lock's final goal.
  std::optional<Eigen::Vector2d> waypoint_m;
  std::vector<Eigen::Vector2d> path_m;
  int floor = 0;           ///< Index of the floor the agent believes it is on (0: the start's).
  bool on_stairs = false;  ///< Off its floor's height: the maps were not updated.
  // Wall time of each part of the step [ms].
  double perception_ms = 0.0, mapping_ms = 0.0, tpm_ms = 0.0, dar_ms = 0.0, planning_ms = 0.0;
};

/// The last DAR frontier choice: its candidates' scores and the TPM points it used.
struct FrontierChoice {
  int step = -1;     ///< Step of the choice; -1 before the first.
  int chosen = -1;   ///< Index into scores of the goal.
  double sci = 0.0;  ///< SCI at the choice.
  DarWeights weights;
  std::vector<FrontierScore> scores;
  std::vector<Eigen::Vector2d> predicted_m;  ///< Map frame.
};

/// The SONAR agent (paper §3.4–3.5); with Exploration::kNearestFrontier the `frontier` baseline
/// on the same maps, locking and navigation; with that and Targeting::kFirstDetection the `fbe`
/// baseline (nearest frontier, the first detection is the goal, geometry maps only). Per step:
/// perception, the fusion maps, target locking; without a lock, DAR chooses a frontier (re-chosen
/// when reached, stale, unreachable or at an interval); A* on the inflated obstacle map gives a
/// path whose 1 m waypoint the local planner follows. Sees only the observation's sensor fields;
/// the ground-truth frame goes to the perception backends, which may be simulated. decide() asks
/// the phases (Phase) in order; each lives in its own file, phase_<name>.cpp, with its state.
class SonarAgent : public Agent {
 public:
  /// `predictor` may be null only when the TPM is unused (TPM disabled, or the frontier mode).
  SonarAgent(const SonarAgentConfig& config, std::unique_ptr<perception::Detector> detector,
             std::unique_ptr<perception::VlmScorer> vlm,
             std::shared_ptr<const prediction::TargetPredictor> predictor);
  ~SonarAgent() override;

  void reset(int goal_category, std::uint64_t seed) override;
  core::Action act(const core::Observation& observation) override;
  std::string name() const override;
  /// Only its perception reads RGB.
  bool usesRgb() const override;
  nlohmann::json episodeInfo() const override;

  const StepTrace& lastStep() const { return trace_; }
  /// The latest DAR choice (empty for the frontier baseline).
  const FrontierChoice& lastChoice() const { return last_choice_; }
  /// What the detector returned for the last observation.
  const perception::DetectionResult& lastDetections() const { return last_detection_; }
  const mapping::FusionMapBuilder& mapBuilder() const { return builder_; }
  /// Floors met in this episode (1 until it changes floor), the current one, and floor `k`'s
  /// maps (the current floor's are mapBuilder()).
  int floorCount() const { return static_cast<int>(floors_.size()); }
  int currentFloor() const { return floor_; }
  const mapping::FusionMapBuilder& floorMaps(int k) const {
    return k == floor_ ? builder_ : *floors_.at(static_cast<std::size_t>(k)).maps;
  }
  const SonarAgentConfig& config() const { return config_; }

 private:
  struct Goal {
    Eigen::Vector2d position_m = Eigen::Vector2d::Zero();
    int chosen_step = 0;
    int failures = 0;
    double best_cost = 1e30;
    int best_cost_step = 0;
    DarWeights weights;  ///< The DAR weights it was chosen with.
  };
  /// What every phase of a step reads: the observation, the pose and the path cost from the
  /// agent to every cell of this step's planning map (nav_).
  struct StepContext {
    const core::Observation& obs;
    const perception::DetectionResult& det;
    core::Pose2 pose;
    std::vector<float> reach;
  };
  /// The locked target and how its approach and verification stand (approach, verify).
  struct LockState {
    std::optional<TargetLock> target;
    bool confirmed = false;  ///< Seen at the lock in some frame from within verify range.
    bool seen_now = false;   ///< A detection of the target at the lock in this frame.
    int misses = 0;          ///< In-view frames without it.
    float best_cost = 0.0f;  ///< Smallest path cost to the lock's goal so far ...
    int best_step = 0;       ///< ... and when.
    int acquired_step = 0;
    bool narrow = false;   ///< Approached on the narrow-passage map.
    double vlm_sum = 0.0;  ///< VLM scores of the frames that showed it (seen_now) ...
    int vlm_frames = 0;    ///< ... and their number.
    /// The heights [m] at which it showed (its boxes at the lock's distance); lo > hi: never.
    double band_lo_m = std::numeric_limits<double>::infinity();
    double band_hi_m = -std::numeric_limits<double>::infinity();
    bool standoff = false;  ///< Not seen from the closest point: looked at from standoff_view_m.
  };
  /// Exploration's goal and the goals given up (explore).
  struct ExploreState {
    std::optional<Goal> goal;
    std::vector<Eigen::Vector2d> blacklist_m;
    float nearest_cost = 0.0f;  ///< Path cost of the cheapest candidate of the last choice.
  };
  /// The end game (end_game).
  struct EndGameState {
    int no_frontier_steps = 0;
    bool second_chance_used = false;
  };

  core::Action decide(const core::Observation& obs, const perception::DetectionResult& det);
  /// Marks `phase` as the one that chose `action`.
  core::Action in(Phase phase, core::Action action);
  core::Action stop(Phase phase, const std::string& reason);

  // Lock tracking and verification (phase_verify.cpp).
  /// Every step: finds or refines the lock, checks it against this frame, rejects a false one.
  void trackLock(const StepContext& ctx);
  /// Takes `found` as the lock (a new one, or the current one moved or refined).
  void adoptLock(TargetLock found);
  /// Whether the VLM doubts the lock: after at least `frames` frames that showed it, their
  /// mean VLM score is below vlm_verify_min_score.
  bool vlmDoubtsLock(int frames) const;
  /// This frame's VLM score reaches vlm_keep_min_score: a miss of the lock does not count.
  bool vlmKeepsLock() const;
  /// With vertical_view_check: the least distance (horizontal, to the lock's centre) from which
  /// the heights the lock showed at are in the frame; 0 when unknown or from anywhere.
  double lockViewDistance() const;
  /// From `distance_m` the lock's heights lie wholly above or below the frame.
  bool lockOutOfVerticalView(double distance_m) const;
  /// Gives the lock up: logged with `why`, and cells within `radius_m` of it never lock again.
  void rejectLock(const char* why, double radius_m);
  void rejectLock(const char* why) { rejectLock(why, config_.reject_radius_m); }
  /// The VLM's rejection: "the VLM does not see it", over vlm_reject_radius_m.
  void rejectLockByVlm();
  /// map.vlm_checked_semantics: the VLM's score on this frame for each label some detection
  /// reports (one question per label; -1 for the others), else empty.
  std::vector<double> labelVlmScores(const core::Observation& observation,
                                     const std::vector<core::Detection>& detections);
  /// kFirstDetection: the most confident detection of the target in this frame at or above the
  /// threshold, placed by its mask's depth (pixels near the median depth), outside rejected cells.
  std::optional<TargetLock> firstDetection(const StepContext& ctx) const;
  bool firstDetectionTargeting() const { return config_.targeting == Targeting::kFirstDetection; }
  /// The VLM is asked every frame by the value-map agent (and by `frontier` for its lock checks
  /// with nearest_frontier_vlm_checks); never by the FBE baseline.
  bool asksVlm() const {
    return config_.components.vm && !firstDetectionTargeting() &&
           (config_.exploration == Exploration::kDar || config_.nearest_frontier_vlm_checks);
  }
  /// At the closest point the map lets the body reach: STOP if the lock is in the frame, else
  /// face it; nullopt when it was rejected.
  std::optional<core::Action> verifyFromClosestPoint(const StepContext& ctx, double distance_m);

  // Approach (phase_approach.cpp).
  /// The action toward a locked target, or nullopt when the lock was rejected on the way.
  std::optional<core::Action> approachLock(const StepContext& ctx);
  /// Where the approach heads: the closest reachable point to the lock, or its standoff point
  /// once the closest point has not shown it.
  std::optional<Eigen::Vector2d> lockGoal(const std::vector<float>& reach) const;
  /// The reachable explored point standoff_view_m (+- 0.1 m) from the lock's centre that is
  /// cheapest to walk to; nullopt when the map has none.
  std::optional<Eigen::Vector2d> standoffGoal(const std::vector<float>& reach) const;

  // Exploration (phase_explore.cpp).
  /// The action toward a frontier goal, or nullopt when no frontier can be reached.
  std::optional<core::Action> explore(const StepContext& ctx);
  /// `incumbent`: the current goal at an interval re-choice (rechoose_margin), else null.
  bool chooseFrontier(const core::Pose2& pose, const std::vector<float>& reach,
                      const DarWeights& weights, const Eigen::Vector2d* incumbent = nullptr);
  bool goalIsStale() const;
  /// The turns in place (and which way) of a look-around from `pose`: initial_spin_turns, or
  /// with look_around_min_unseen_m2 > 0 those that face the unseen floor around it (0: none).
  std::pair<int, core::Action> lookAroundTurns(const core::Pose2& pose) const;
  /// Turn in place `turns` times from this step on and restart the look-around odometer.
  void lookAround(int turns, core::Action direction);

  // Recovery on the narrow-passage map (phase_recover.cpp).
  /// With no frontier reachable on the usual map: the narrow-passage map from the next step, or
  /// nullopt when it is already on (or disabled).
  std::optional<core::Action> recoverOnNarrowMap();
  /// Before a lock is given up because the usual planning map lets the body nowhere near it:
  /// true if the lock now gets the narrow-passage map instead (its progress clock restarts).
  bool approachOnNarrowMap();
  /// Planning in the narrow-passage mode: for the rest of the episode, or for the current lock.
  bool narrow() const { return narrow_step_ >= 0 || lock_.narrow; }
  const NavigationMapConfig& navigationConfig() const;

  // Floors (phase_change_floor.cpp).
  /// An exit being approached or a flight being walked: its action, else nullopt.
  std::optional<core::Action> changeFloor(const StepContext& ctx);
  /// Picks an exit (cheapest path) and starts for it when its path cost plus exit_cost_m is
  /// below `frontier_cost` (infinity: no frontier left); returns its first action.
  std::optional<core::Action> leaveFloor(const StepContext& ctx, float frontier_cost);
  /// The action along the flight; handles arrival and failure.
  std::optional<core::Action> walkStairs(const StepContext& ctx);
  void failExit(const char* why);
  void arrive(const core::Pose2& pose);
  /// Parks the current floor's maps and brings floor `k`'s in.
  void switchFloor(int k);
  bool floorsOn() const { return config_.components.floors; }
  double floorHeight() const;

  // End game (phase_end_game.cpp).
  core::Action endGame(const StepContext& ctx);

  core::Action followPath(const core::Observation& obs, const core::Pose2& pose,
                          const Eigen::Vector2d& goal_m, bool* failed);

  SonarAgentConfig config_;
  std::unique_ptr<perception::Detector> detector_;
  std::unique_ptr<perception::VlmScorer> vlm_;
  std::shared_ptr<const prediction::TargetPredictor> predictor_;
  mapping::FusionMapBuilder builder_;
  TargetLocker locker_;
  DarScorer dar_;
  planning::GreedyLocalPlanner local_;
  planning::GreedyLocalPlanner narrow_local_;  // the narrow-passage mode's local planner ...
  NavigationMapConfig narrow_navigation_;      // ... and planning map

  // Episode state.
  int target_ = -1;
  int step_ = 0;
  StepTrace trace_;
  FrontierChoice last_choice_;
  perception::DetectionResult last_detection_;
  std::optional<double> vlm_score_;  ///< This frame's VLM score, when the VLM was asked.
  NavigationMap nav_;
  // The cost field of nav_ from the agent's cell. Pure (the same map and start give the same
  // field), so it needs no reset between episodes.
  planning::CostFieldCache reach_cache_;
  std::vector<Eigen::Vector2d> visited_m_;
  std::vector<Eigen::Vector2d> walked_m_;  // visited on the way to a flight and along it
  LockState lock_;
  std::vector<std::uint8_t> rejected_;  // per map cell: part of a lock found false
  ExploreState explore_;
  int narrow_step_ = -1;        // when the narrow-passage mode was switched on; -1: not (yet)
  int first_narrow_step_ = -1;  // the episode's first switch (narrow_step_ is per floor)
  EndGameState end_;
  int look_until_ = 0;  // turn in place until this step (the start, a new floor, a goal reached)
  core::Action look_turn_ = core::Action::kTurnLeft;  // which way
  double walked_since_look_m_ = 0.0;                // path length since the last look-around began
  std::optional<Eigen::Vector2d> last_position_m_;  // the odometer's last reading, off flights

  /// One floor's memory. The current floor's maps, visited cells, rejected cells and
  /// blacklist are the agent's members; the others' are parked here.
  struct FloorMemory {
    double elevation_m = 0.0;  ///< Height above the start.
    std::optional<mapping::FusionMapBuilder> maps;
    std::vector<Eigen::Vector2d> visited_m, walked_m, blacklist_m;
    std::vector<std::uint8_t> rejected;
    StairMap stairs;
    std::vector<Eigen::Vector2d> failed_exits_m;
    /// Flights walked from or to this floor: from the entry the walk started at to the point it
    /// arrived at (one 2-D frame for all floors), and the floor at its other end.
    struct Link {
      Eigen::Vector2d from_m, to_m;
      int floor = 0;
    };
    std::vector<Link> links;
    bool exhausted = false;  ///< Left with no frontier to explore.
  };
  /// The exit chosen, and its walk once started.
  struct ExitState {
    StairExit exit;
    bool exhausted = false;  ///< Chosen because no frontier was left.
    int chosen_step = 0;
    float best_cost = 1e30f;
    int best_step = 0;
    bool walking = false;
    int walk_step = 0;
    double start_height_m = 0.0, last_height_m = 0.0;
    bool left_floor = false;
    bool returning = false;    // stuck on the flight: walking it back
    bool flipped = false;      // the direction was reversed once before leaving the floor
    double heading_rad = 0.0;  // on the flight: the heading of the last step that went through
    bool searching = false;    // after a bump: trying headings around it
    double bump_yaw_rad = 0.0, search_yaw_rad = 0.0;
    int tries = 0;
  };
  std::vector<FloorMemory> floors_;
  int floor_ = 0;
  std::optional<ExitState> exit_;
  core::Action last_action_ = core::Action::kStop;

  // Episode statistics (episodeInfo()).
  int locks_ = 0, endgame_locks_ = 0, false_locks_ = 0, frontier_choices_ = 0, plan_failures_ = 0,
      blacklisted_ = 0;
  int first_lock_step_ = -1, perception_failures_ = 0, narrow_lock_approaches_ = 0;
  double sci_sum_ = 0.0;
  std::deque<double> sci_recent_;  ///< The last sci_window_steps frames' SCI.
  std::array<int, kNumPhases> phase_steps_{};
  int floor_changes_ = 0, failed_exits_ = 0;
  std::map<std::string, int> reject_reasons_;
  /// How each lock ended (rejected, or the STOP at it): step, centre (map frame), the floor's
  /// height over the start's [m], and the reason. Episode info "lock_log"; the evaluation
  /// checks each against the house (eval::lockAnatomy).
  nlohmann::json lock_log_ = nlohmann::json::array();
  void logLock(const std::string& outcome);
  std::string stop_reason_;
};

}  // namespace sonar::policy
