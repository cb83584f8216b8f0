#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sonar/eval/dataset.hpp"
#include "sonar/eval/episode_session.hpp"
#include "sonar/eval/metrics.hpp"
#include "sonar/eval/sharding.hpp"
#include "sonar/policy/agent.hpp"
#include "sonar/sim/geodesic.hpp"
#include "sonar/sim/simulator.hpp"

namespace sonar::eval {

/// Ground truth an evaluation may hand to the oracle agent, and to no other.
struct Privileged {
  const sim::Simulator* simulator = nullptr;          ///< The worker's simulator (world pose).
  const sim::GeodesicField* goal_distance = nullptr;  ///< Distance to the episode's view points.
};

/// Makes one agent per worker. `privileged` stays valid for the worker's life and is updated
/// before every episode; only the oracle may keep it.
using AgentFactory = std::function<std::unique_ptr<policy::Agent>(const Privileged& privileged)>;

/// Watches one episode as it runs (videos, panels); called on the worker thread running it.
/// Destroyed without onEnd() when the run is interrupted mid-episode.
class EpisodeObserver {
 public:
  virtual ~EpisodeObserver() = default;
  /// After the agent chose `action` for `observation`, before the simulator applies it.
  virtual void onStep(const core::Observation& observation, const policy::Agent& agent,
                      core::Action action, const sim::Simulator& simulator) = 0;
  /// The episode's recorded result; `trail_world` is every position of the agent.
  virtual void onEnd(const EpisodeResult& result,
                     const std::vector<Eigen::Vector2d>& trail_world) = 0;
};

/// Makes an observer for an episode, or null to watch nothing. `nav` is the scene's
/// navigability, one grid per walking layer (floors first; for pictures of the house); both
/// outlive the observer.
using ObserverFactory = std::function<std::unique_ptr<EpisodeObserver>(
    const Episode& episode, const std::shared_ptr<const sim::Scene>& scene,
    const sim::LayeredNav& nav)>;

/// Workers elsewhere (the MPI ranks of `sonar eval --mpi`) that take episodes from the same
/// queue as the runner's own threads.
class RemoteWorkers {
 public:
  virtual ~RemoteWorkers() = default;
  /// Serves the remote workers until every one is done, on the runner's calling thread:
  /// `take(n)` hands out up to n pending episodes (dataset indices; empty when none is left),
  /// `finished(line)` records the results line a remote worker sent for one.
  virtual void serve(const std::function<std::vector<std::size_t>(std::size_t)>& take,
                     const std::function<void(const std::string&)>& finished) = 0;
};

struct RunnerConfig {
  std::string out_dir;  ///< run.json, episodes.jsonl, summary.json, summary.md go here.
  std::string agent_name = "random";
  std::vector<std::string> disabled;  ///< Ablation switches, echoed into the summary.
  int jobs = 1;                       ///< Worker threads; results do not depend on it.
  int max_steps = 500;                ///< Habitat ObjectNav step limit.
  int max_episodes = 0;               ///< 0: all; else the first N episodes of the dataset.
  Shard shard;                        ///< Only this shard of those episodes (sharding.hpp).
  std::uint64_t seed = 0;             ///< Mixed with each episode id into the agent's seed.
  bool resume = false;   ///< Keep finished episodes of out_dir/episodes.jsonl (same run.json).
  bool progress = true;  ///< Progress line on stderr when it is a terminal.
  sim::SimulatorConfig simulator;
  int target_seen_min_pixels = 200;  ///< A goal object "seen" when it covers this many pixels.
  int stuck_window_steps = 100;      ///< Timed-out episodes that moved less than
  double stuck_radius_m = 0.5;       ///< this far over the last window count as "stuck".
  ObserverFactory observer;          ///< Optional per-episode observer (videos).
  nlohmann::json agent_config;       ///< Echoed into summary.json as `agent_config` if set.
  /// Also run episodes on these (then `jobs` local threads run beside them); not owned.
  RemoteWorkers* remote = nullptr;
  /// At the end, rewrite episodes.jsonl in the order a single-worker run writes it.
  bool canonical_order = false;
};

struct RunOutcome {
  nlohmann::json summary;
  int episodes_run = 0;  ///< Finished in this run (not counting resumed ones).
  bool interrupted = false;
};

/// Runs the episodes, appending one line per finished episode to episodes.jsonl (flushed),
/// and writes summary.json and summary.md over everything finished. run.json, written first,
/// records what decides the results (agent, switches, seed, step limit, dataset info, agent
/// config); resuming into a folder whose run.json differs throws core::InputError naming it
/// and the first differing key, before anything there changes. Per-episode seeds make
/// results identical for any number of jobs. Throws core::InputError for unreadable scenes.
RunOutcome runEvaluation(const EpisodeDataset& dataset, const AgentFactory& factory,
                         const RunnerConfig& config);

/// A remote worker's side of runEvaluation with RunnerConfig::remote: `request()` returns the
/// next block of dataset indices to run (empty: done), `send(line)` returns one result line.
/// Writes nothing.
void runRemoteWorker(const EpisodeDataset& dataset, const AgentFactory& factory,
                     const RunnerConfig& config,
                     const std::function<std::vector<std::size_t>()>& request,
                     const std::function<void(const std::string&)>& send);

/// Writes summary.json, summary.md and summary.html of `results` (the run's selected and
/// finished episodes) into `out_dir`; `identity` is the run's run.json (agent, switches, seed,
/// step limit, dataset info, agent config). Returns the summary.
nlohmann::json writeRunSummary(const std::string& out_dir,
                               const std::vector<EpisodeResult>& results,
                               const nlohmann::json& identity, bool complete);

/// The order a single-worker run finishes episodes in: by scene, then dataset order. `index`
/// gives each episode's position in the dataset.
void sortCanonically(std::vector<EpisodeResult>& results,
                     const std::function<std::size_t(const std::string&)>& index);

/// The first key path where two JSON documents differ ("agent_config.tpm_checkpoint"), or ""
/// when they are equal; "run" (or the prefix) when they differ at the top.
std::string firstDifference(const nlohmann::json& a, const nlohmann::json& b,
                            const std::string& prefix = "");

/// Asks running evaluations to stop after their current step (async-signal-safe).
void requestStop();
/// Clears a previous stop request.
void clearStopRequest();

/// The per-episode settings of a run (EpisodeSession).
EpisodeRules episodeRules(const RunnerConfig& config);

/// Seed of an episode's agent: the run seed mixed with a hash of the episode id.
std::uint64_t episodeSeed(std::uint64_t run_seed, const std::string& episode_id);

}  // namespace sonar::eval
