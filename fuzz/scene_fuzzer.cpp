// Scene JSON (sonar scene files): parse, then sceneFromJson.
#include <nlohmann/json.hpp>

#include "fuzz_util.hpp"
#include "sonar/sim/scene_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto json = nlohmann::json::parse(data, data + size, nullptr, false);
  if (json.is_discarded()) return 0;  // loadScene reports unparsable JSON before this point
  sonar::fuzz::acceptOrOneLineError([&] { sonar::sim::sceneFromJson(json, "fuzz.json"); });
  return 0;
}
