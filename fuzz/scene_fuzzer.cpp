// Scene JSON (sonar scene files): what loadScene does to a file's text, parseJsonText then
// sceneFromJson, without the file; then the navigation grid every command lays over a scene it
// loaded, one per walking layer (so far points and huge sizes that parse are caught where they
// would overflow, and floors and stairs are walked).
#include "fuzz_util.hpp"
#include "sonar/core/json_reader.hpp"
#include "sonar/sim/geodesic.hpp"
#include "sonar/sim/scene_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = sonar::fuzz::bytes(data, size);
  sonar::fuzz::acceptOrOneLineError([&] {
    const auto scene =
        sonar::sim::sceneFromJson(sonar::core::parseJsonText(text, "fuzz.json"), "fuzz.json");
    sonar::sim::buildLayeredNav(scene, sonar::sim::NavigabilityConfig{});
  });
  return 0;
}
