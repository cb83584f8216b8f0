#pragma once

#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "sonar/eval/runner.hpp"
#include "sonar/perception/simulated_vlm.hpp"
#include "sonar/policy/sonar_agent.hpp"

namespace sonar::apps {

/// Which agent `sonar eval`, `sonar ablate` and `sonar bench step` build, and with what.
struct AgentOptions {
  std::string agent = "sonar";        ///< sonar, frontier, oracle or random.
  std::vector<std::string> disabled;  ///< STL, MOL, TPM, VM (sonar only).
  /// Simulated detector preset; empty: the dataset's (`info.detector`, else "default").
  std::string detector;
  /// House generator profile whose priors the simulated VLM's relatedness table comes from
  /// (the dataset's `info.profile`, else "default").
  std::string profile = "default";
  std::string tpm_checkpoint;     ///< Empty: the committed models/tpm/tpm.pt.
  std::string config_file;        ///< YAML overrides of the agent config (may be empty).
  std::string perception_url;     ///< Both perception services at this URL (may be empty).
  std::string perception_config;  ///< YAML perception settings (may be empty).
};

/// Adds --detector, --tpm, --config, --perception and --perception-config (perception preset,
/// TPM checkpoint, settings file, HTTP perception services) to a command, storing them in
/// `options`.
void addAgentFlags(CLI::App& command, AgentOptions& options);

/// The runner flags `sonar eval` and `sonar ablate` share.
struct RunFlags {
  int episodes = 0, jobs = 1, max_steps = 500;
  std::uint64_t seed = 0;
  bool resume = false, no_progress = false;
  std::string shard;  ///< "K/N", empty: the whole run.
  bool mpi = false;   ///< Run on the MPI ranks of mpirun (distributed.hpp).
  int mpi_block = 4;  ///< Episodes rank 0 hands out per request.
};
/// Adds --episodes, --jobs, --seed, --max-steps, --shard, --mpi, --mpi-block, --resume and
/// --no-progress.
void addRunFlags(CLI::App& command, RunFlags& flags);
/// Checks the flags (core::InputError naming the flag) and copies them into `config`.
void applyRunFlags(const RunFlags& flags, eval::RunnerConfig& config);

/// The agent configuration those options give (SONAR's defaults plus the switches).
policy::SonarAgentConfig sonarAgentConfig(const AgentOptions& options);

/// An agent ready to run.
struct AgentSetup {
  eval::AgentFactory factory;  ///< Makes one agent per worker.
  /// What `summary.json` and `run.json` record as `agent_config`: the SONAR agent's settings,
  /// the TPM checkpoint and a hash of its bytes when the agent uses one, the simulated detector
  /// preset when no detector service is set, and the perception services' settings when they
  /// are; null for the oracle and random agents.
  nlohmann::json run_config;
};

/// Fills what the options leave to the dataset: the detector preset (when --detector was not
/// given) and the house profile, from the dataset's `info` (hard splits: realistic, mp3d).
/// Returns whether it changed anything.
bool applyDatasetDefaults(const nlohmann::json& dataset_info, AgentOptions& options);

/// Checks the options (unknown agent or component, a bad checkpoint: core::InputError naming
/// the flag or file) and sets the agent up, reading each settings file once.
AgentSetup makeAgent(const AgentOptions& options);

/// A dataset and the agent for a run of it, set up as `sonar eval` does: bad agent options fail
/// before the dataset is read; the dataset's `info` may then fill in the detector preset and
/// house profile (applyDatasetDefaults), and the agent is made again with them. `options` ends
/// with what the run used.
struct EvalSetup {
  eval::EpisodeDataset dataset;
  AgentSetup agent;
};
EvalSetup setUpEval(AgentOptions& options, const std::string& dataset_path);

/// The simulated VLM's relatedness table for houses of a generator profile: P(label | room
/// type) from that profile's priors (default: the same table as defaultRelatedness()).
perception::RelatednessTable relatednessForProfile(const std::string& profile);

/// Path of the committed TPM checkpoint.
std::string defaultTpmCheckpoint();

}  // namespace sonar::apps
