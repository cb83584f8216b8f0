// ProcTHOR house JSON, a house file or JSON lines of a split: forEachProcthorHouse, then the
// import of each house (lenient and strict).
#include "fuzz_util.hpp"
#include "sonar/sim/procthor_import.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = sonar::fuzz::asFile(sonar::fuzz::bytes(data, size), ".json");
  sonar::fuzz::acceptOrOneLineError([&] {
    sonar::sim::forEachProcthorHouse(path, [&](const sonar::sim::ProcthorHouse& house) {
      for (const bool lenient : {false, true}) {
        sonar::sim::ProcthorImportOptions options;
        options.lenient = lenient;
        sonar::fuzz::acceptOrOneLineError([&] {
          sonar::sim::importProcthorHouse(*house.json, house.source, "fuzz", options);
        });
      }
      return house.index < 3;
    });
  });
  return 0;
}
