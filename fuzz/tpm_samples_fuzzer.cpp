// TPM sample files (sonar tpm make-data output, read by train and evaluate): the header, then
// the samples, which must not allocate beyond what the file holds.
#include "fuzz_util.hpp"
#include "sonar/prediction/map_encoding.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = sonar::fuzz::asFile(sonar::fuzz::bytes(data, size), ".bin");
  sonar::fuzz::acceptOrOneLineError([&] {
    const auto input = sonar::prediction::readSampleInput(path);
    sonar::prediction::readSamples(path, input);
  });
  return 0;
}
