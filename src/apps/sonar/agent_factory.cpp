#include "apps/sonar/agent_factory.hpp"

#include <memory>

#include "apps/sonar/agent_config_io.hpp"
#include "sonar/core/error.hpp"
#include "sonar/eval/oracle_agent.hpp"
#include "sonar/perception/simulated_detector.hpp"
#include "sonar/perception/simulated_vlm.hpp"
#include "sonar/policy/random_agent.hpp"
#include "sonar/prediction/target_prediction_module.hpp"

namespace sonar::apps {

perception::RelatednessTable defaultRelatedness();  // perceive_commands.cpp

void addAgentFlags(CLI::App& command, AgentOptions& o) {
  command.add_option("--detector", o.detector, "Simulated detector preset: default or clean");
  command.add_option("--tpm", o.tpm_checkpoint, "TPM checkpoint (default: models/tpm/tpm.pt)");
  command.add_option("--config", o.config_file,
                     "YAML overrides of the agent config (see configs/sonar.yaml)");
}

void addRunFlags(CLI::App& command, RunFlags& f) {
  command.add_option("--episodes", f.episodes, "Only the first N episodes");
  command.add_option("--jobs", f.jobs, "Worker threads (results are identical for any value)");
  command.add_option("--seed", f.seed, "Run seed");
  command.add_option("--max-steps", f.max_steps, "Step limit (default 500)");
  command.add_flag("--resume", f.resume, "Keep finished episodes in --out and continue");
  command.add_flag("--no-progress", f.no_progress, "No progress line");
}

void applyRunFlags(const RunFlags& f, eval::RunnerConfig& config) {
  if (f.episodes < 0) throw core::InputError("--episodes", "", "expected a non-negative integer");
  if (f.max_steps <= 0) throw core::InputError("--max-steps", "", "expected a positive integer");
  config.jobs = f.jobs;
  config.max_episodes = f.episodes;
  config.max_steps = f.max_steps;
  config.seed = f.seed;
  config.resume = f.resume;
  config.progress = !f.no_progress;
}

policy::SonarAgentConfig sonarAgentConfig(const AgentOptions& o) {
  policy::SonarAgentConfig config;
  if (!o.config_file.empty()) applyAgentConfigFile(o.config_file, config);
  config.components = policy::componentsWithout(o.disabled, "--disable");
  if (o.agent == "frontier") config.exploration = policy::Exploration::kNearestFrontier;
  return config;
}

eval::AgentFactory makeAgentFactory(const AgentOptions& o) {
  if (!o.disabled.empty() && o.agent != "sonar")
    throw core::InputError("--disable", "", "only the sonar agent has components to disable");
  if (o.agent == "random")
    return [](const eval::Privileged&) { return std::make_unique<policy::RandomAgent>(); };
  if (o.agent == "oracle")
    return [](const eval::Privileged& p) { return std::make_unique<eval::OracleAgent>(p); };
  if (o.agent != "sonar" && o.agent != "frontier") {
    throw core::InputError("--agent", "",
                           "expected sonar, oracle, random or frontier, got '" + o.agent + "'");
  }
  const policy::SonarAgentConfig config = sonarAgentConfig(o);
  const perception::SimulatedDetectorConfig detector = perception::detectorPreset(o.detector);
  const bool needs_tpm = config.exploration == policy::Exploration::kDar && config.components.tpm;
  const std::string checkpoint =
      o.tpm_checkpoint.empty() ? defaultTpmCheckpoint() : o.tpm_checkpoint;
  // Load once now so a bad checkpoint fails before any episode runs; each worker loads its own
  // copy (one libtorch thread each).
  if (needs_tpm) prediction::TargetPredictor check(checkpoint, 1);
  const auto relatedness = std::make_shared<perception::RelatednessTable>(defaultRelatedness());
  return [config, detector, needs_tpm, checkpoint, relatedness](const eval::Privileged&) {
    std::shared_ptr<const prediction::TargetPredictor> tpm;
    if (needs_tpm) tpm = std::make_shared<prediction::TargetPredictor>(checkpoint, 1);
    return std::make_unique<policy::SonarAgent>(
        config, std::make_unique<perception::SimulatedDetector>(detector),
        std::make_unique<perception::SimulatedVlm>(*relatedness), tpm);
  };
}

}  // namespace sonar::apps
