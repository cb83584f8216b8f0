#pragma once

#include <map>
#include <string>
#include <variant>
#include <vector>

#include <nlohmann/json.hpp>

namespace sonar::apps {

/// One setting of a YAML settings file: its key path ("dar.epsilon") and the field it sets.
/// A string map takes a whole YAML map of strings (e.g. `synonyms: {cushion: pillow}`).
struct Setting {
  using StringMap = std::map<std::string, std::string>;
  std::string path;
  std::variant<double*, int*, bool*, std::string*, StringMap*> field;
};

/// Sets fields from a YAML file of nested maps mirroring `settings`' key paths. An unreadable
/// file, an unknown key or a value of the wrong type throws core::InputError naming the file
/// and the key path. An empty file changes nothing.
void applyYamlSettings(const std::string& path, const std::vector<Setting>& settings);

/// The settings' current values as nested JSON (echoed into results files).
nlohmann::json settingsJson(const std::vector<Setting>& settings);

}  // namespace sonar::apps
