// Episode datasets (.json.gz in Habitat's layout, or plain JSON): loadDataset.
#include "fuzz_util.hpp"
#include "sonar/eval/dataset.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = sonar::fuzz::asFile(sonar::fuzz::bytes(data, size), ".json.gz");
  sonar::fuzz::acceptOrOneLineError([&] { sonar::eval::loadDataset(path); });
  return 0;
}
