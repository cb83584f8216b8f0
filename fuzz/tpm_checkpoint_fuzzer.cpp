// TPM checkpoints (tpm.pt): the archive, its sonar_version / sonar_input header tensors and the
// weights' shapes and values, as TargetPredictor checks them before any inference.
#include "fuzz_util.hpp"
#include "sonar/prediction/target_prediction_module.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = sonar::fuzz::asFile(sonar::fuzz::bytes(data, size), ".pt");
  sonar::fuzz::acceptOrOneLineError([&] { sonar::prediction::TargetPredictor predictor(path); });
  return 0;
}
