#include "apps/sonar/perception_config_io.hpp"

#include <vector>

#include "apps/sonar/yaml_settings.hpp"
#include "sonar/core/error.hpp"

namespace sonar::apps {

namespace {

void addService(const std::string& prefix, perception::ServiceConfig& s,
                std::vector<Setting>& out) {
  out.push_back({prefix + ".url", &s.url});
  out.push_back({prefix + ".timeout_ms", &s.timeout_ms});
  out.push_back({prefix + ".retries", &s.retries});
  out.push_back({prefix + ".backoff_ms", &s.backoff_ms});
  out.push_back({prefix + ".retry_after_s", &s.retry_after_s});
}

/// The settings by key path; one table serves reading and echoing. Synonyms, simulation fields
/// and JPEG quality are read into the detector's frame settings and copied to the VLM's.
std::vector<Setting> settings(PerceptionConfig& c) {
  std::vector<Setting> out;
  addService("detector", c.detector.service, out);
  out.push_back({"detector.box_threshold", &c.detector.box_threshold});
  out.push_back({"detector.text_threshold", &c.detector.text_threshold});
  addService("vlm", c.vlm.service, out);
  out.push_back({"vlm.model", &c.vlm.model});
  out.push_back({"vlm.prompt", &c.vlm.prompt});
  out.push_back({"vlm.top_logprobs", &c.vlm.top_logprobs});
  out.push_back({"synonyms", &c.detector.frame.synonyms});
  out.push_back({"simulation_fields", &c.detector.frame.simulation_fields});
  out.push_back({"jpeg_quality", &c.detector.frame.jpeg_quality});
  return out;
}

template <typename T>
void checkRange(T value, T lo, T hi, const std::string& source, const std::string& key) {
  if (value < lo || value > hi) {
    throw core::InputError(source, key,
                           "expected a value in [" + std::to_string(lo) + ", " +
                               std::to_string(hi) + "], got " + std::to_string(value));
  }
}

void checkService(const perception::ServiceConfig& s, const std::string& prefix,
                  const std::string& source) {
  if (!s.url.empty()) perception::parseServiceUrl(s.url, source + ": " + prefix + ".url");
  checkRange(s.timeout_ms, 1, 600000, source, prefix + ".timeout_ms");
  checkRange(s.retries, 0, 5, source, prefix + ".retries");
  checkRange(s.backoff_ms, 0, 10000, source, prefix + ".backoff_ms");
  checkRange(s.retry_after_s, 0.0, 3600.0, source, prefix + ".retry_after_s");
}

void check(const PerceptionConfig& c, const std::string& source) {
  checkService(c.detector.service, "detector", source);
  checkService(c.vlm.service, "vlm", source);
  checkRange(c.detector.box_threshold, 0.0, 1.0, source, "detector.box_threshold");
  checkRange(c.detector.text_threshold, 0.0, 1.0, source, "detector.text_threshold");
  checkRange(c.vlm.top_logprobs, 1, 20, source, "vlm.top_logprobs");
  if (c.vlm.prompt.find("{target}") == std::string::npos)
    throw core::InputError(source, "vlm.prompt", "must contain {target}");
  checkRange(c.detector.frame.jpeg_quality, 1, 100, source, "jpeg_quality");
  perception::checkSynonyms(c.detector.frame.synonyms, source + ": synonyms");
  if (c.detector.service.url.empty() && c.vlm.service.url.empty())
    throw core::InputError(source, "", "sets neither detector.url nor vlm.url");
}

}  // namespace

std::optional<PerceptionConfig> perceptionConfig(const std::string& url, const std::string& file) {
  if (url.empty() && file.empty()) return std::nullopt;
  PerceptionConfig c;
  c.detector.frame.synonyms = perception::defaultSynonyms();
  if (!file.empty()) applyYamlSettings(file, settings(c));
  if (!url.empty()) {
    perception::parseServiceUrl(url, "--perception");
    c.detector.service.url = c.vlm.service.url = url;
  }
  check(c, file.empty() ? "--perception" : file);
  c.vlm.frame = c.detector.frame;
  return c;
}

nlohmann::json perceptionConfigJson(const PerceptionConfig& config) {
  PerceptionConfig copy = config;
  return settingsJson(settings(copy));
}

}  // namespace sonar::apps
