// YAML settings files: the agent config (--config) and the perception config
// (--perception-config), both through applyYamlSettings.
#include "apps/sonar/agent_config_io.hpp"
#include "apps/sonar/perception_config_io.hpp"
#include "fuzz_util.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = sonar::fuzz::asFile(sonar::fuzz::bytes(data, size), ".yaml");
  sonar::fuzz::acceptOrOneLineError([&] {
    sonar::policy::SonarAgentConfig config;
    sonar::apps::applyAgentConfigFile(path, config);
    sonar::apps::agentConfigJson(config);
  });
  sonar::fuzz::acceptOrOneLineError(
      [&] { sonar::apps::perceptionConfig("http://127.0.0.1:1", path); });
  return 0;
}
