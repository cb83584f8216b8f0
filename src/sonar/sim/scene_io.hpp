#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "sonar/sim/scene.hpp"

namespace sonar::sim {

/// Scene from its JSON form (docs/scene-format.md). Validates every field and throws
/// core::InputError naming `source` and the first bad field, e.g.
/// "house.json: objects[3].size: expected 3 positive numbers".
Scene sceneFromJson(const nlohmann::json& json, const std::string& source);

/// JSON form of a scene; sceneFromJson(sceneToJson(s)) == s exactly.
nlohmann::json sceneToJson(const Scene& scene);

/// Loads and validates a scene file (throws core::InputError).
Scene loadScene(const std::string& path);

/// Serialised text of a scene (deterministic: same scene, same bytes).
std::string sceneToText(const Scene& scene);

/// Writes a scene file atomically (throws core::InputError when it cannot).
void saveScene(const Scene& scene, const std::string& path);

}  // namespace sonar::sim
