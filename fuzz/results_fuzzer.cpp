// Lines of episodes.jsonl (read back by --resume, merge and compare): resultFromLine, and what
// it accepts must write back to a line that reads the same.
#include "fuzz_util.hpp"
#include "sonar/eval/metrics.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string line = sonar::fuzz::bytes(data, size);
  sonar::fuzz::acceptOrOneLineError([&] {
    const auto result = sonar::eval::resultFromLine(line, "episodes.jsonl", 1);
    const std::string again = sonar::eval::resultToJson(result).dump();
    const auto reread = sonar::eval::resultFromLine(again, "episodes.jsonl", 1);
    if (sonar::eval::resultToJson(reread).dump() != again) std::abort();
  });
  return 0;
}
