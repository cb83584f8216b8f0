#pragma once

#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "sonar/perception/http_backends.hpp"

namespace sonar::apps {

/// The HTTP perception services an agent uses (docs/real-models.md). A backend whose URL is
/// empty stays simulated.
struct PerceptionConfig {
  perception::HttpDetectorConfig detector;
  perception::HttpVlmConfig vlm;
};

/// The configuration `--perception URL` and `--perception-config FILE` give, or nullopt when
/// both are empty. The file (YAML, see configs/perception.yaml) is read first; URL then sets
/// both services' URLs. A bad URL, an unknown key, a value of the wrong type or out of range
/// throws core::InputError naming the flag or the file and key.
std::optional<PerceptionConfig> perceptionConfig(const std::string& url, const std::string& file);

/// Every setting as nested JSON (echoed into summary.json).
nlohmann::json perceptionConfigJson(const PerceptionConfig& config);

}  // namespace sonar::apps
