// Episode datasets (.json.gz in Habitat's layout, or plain JSON): loadDataset. An input that
// starts with gzip's magic bytes is read as a .json.gz file, any other as a .json file, so the
// mutations of the plain-JSON seed reach the dataset reader instead of dying in the gunzip.
#include "fuzz_util.hpp"
#include "sonar/eval/dataset.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const bool gzip = size >= 2 && data[0] == 0x1f && data[1] == 0x8b;
  const std::string path =
      sonar::fuzz::asFile(sonar::fuzz::bytes(data, size), gzip ? ".json.gz" : ".json");
  sonar::fuzz::acceptOrOneLineError([&] { sonar::eval::loadDataset(path); });
  return 0;
}
