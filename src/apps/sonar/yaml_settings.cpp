#include "apps/sonar/yaml_settings.hpp"

#include <algorithm>

#include <yaml-cpp/yaml.h>

#include "sonar/core/error.hpp"

namespace sonar::apps {

namespace {

void setValue(const YAML::Node& value, const Setting& setting) {
  std::visit(
      [&](auto* field) {
        using T = std::remove_pointer_t<decltype(field)>;
        if constexpr (std::is_same_v<T, Setting::StringMap>) {
          if (!value.IsMap()) throw YAML::Exception(YAML::Mark::null_mark(), "expected a map");
          T map;
          for (const auto& kv : value) {
            if (!kv.second.IsScalar()) throw YAML::Exception(YAML::Mark::null_mark(), "scalar");
            map[kv.first.as<std::string>()] = kv.second.as<std::string>();
          }
          *field = std::move(map);
        } else {
          if (!value.IsScalar()) throw YAML::Exception(YAML::Mark::null_mark(), "scalar");
          *field = value.as<T>();
        }
      },
      setting.field);
}

void walk(const YAML::Node& node, const std::string& prefix, const std::string& file,
          const std::vector<Setting>& settings) {
  if (!node.IsMap()) throw core::InputError(file, prefix, "expected a map of settings");
  for (const auto& kv : node) {
    // A key that is a map or a list (fuzzer: config) names no setting.
    if (!kv.first.IsScalar()) throw core::InputError(file, prefix, "expected a setting name");
    const std::string key =
        prefix.empty() ? kv.first.as<std::string>() : prefix + "." + kv.first.as<std::string>();
    const auto it = std::find_if(settings.begin(), settings.end(),
                                 [&](const Setting& s) { return s.path == key; });
    if (it == settings.end() && kv.second.IsMap()) {
      walk(kv.second, key, file, settings);
      continue;
    }
    if (it == settings.end()) throw core::InputError(file, key, "unknown setting");
    try {
      setValue(kv.second, *it);
    } catch (const YAML::Exception&) {
      throw core::InputError(file, key, "value of the wrong type");
    }
  }
}

}  // namespace

void applyYamlSettings(const std::string& path, const std::vector<Setting>& settings) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw core::InputError(path, "", "cannot read the file");
  } catch (const YAML::Exception& e) {
    throw core::InputError(path, "", std::string("not valid YAML: ") + e.what());
  }
  if (root.IsNull()) return;  // an empty file changes nothing
  walk(root, "", path, settings);
}

nlohmann::json settingsJson(const std::vector<Setting>& settings) {
  nlohmann::json out = nlohmann::json::object();
  for (const Setting& s : settings) {
    nlohmann::json* node = &out;
    std::string rest = s.path;
    for (std::size_t dot; (dot = rest.find('.')) != std::string::npos; rest = rest.substr(dot + 1))
      node = &(*node)[rest.substr(0, dot)];
    std::visit([&](auto* field) { (*node)[rest] = *field; }, s.field);
  }
  return out;
}

}  // namespace sonar::apps
