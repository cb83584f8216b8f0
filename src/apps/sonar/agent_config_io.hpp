#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "sonar/policy/sonar_agent.hpp"

namespace sonar::apps {

/// Overrides fields of `config` from a YAML file of nested maps mirroring the config structs
/// (e.g. `dar: {epsilon: 0.5}`, `stop_distance_m: 0.8`); see configs/sonar.yaml. An unreadable
/// file, an unknown key or a value of the wrong type throws core::InputError naming the file
/// and the key path.
void applyAgentConfigFile(const std::string& path, policy::SonarAgentConfig& config);

/// Every tunable number of the agent as nested JSON (echoed into summary.json).
nlohmann::json agentConfigJson(const policy::SonarAgentConfig& config);

}  // namespace sonar::apps
