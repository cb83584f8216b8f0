// Scene JSON (sonar scene files): what loadScene does to a file's text, parseJsonText then
// sceneFromJson, without the file.
#include "fuzz_util.hpp"
#include "sonar/core/json_reader.hpp"
#include "sonar/sim/scene_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = sonar::fuzz::bytes(data, size);
  sonar::fuzz::acceptOrOneLineError([&] {
    sonar::sim::sceneFromJson(sonar::core::parseJsonText(text, "fuzz.json"), "fuzz.json");
  });
  return 0;
}
