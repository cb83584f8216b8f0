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
