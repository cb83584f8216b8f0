// HTTP replies and requests of the perception protocol (docs/perception-protocol.md): every
// parser must return a value or an error, and what it accepts must be well-formed.

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "sonar/perception/perception_protocol.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace sonar::perception;
  const std::string input(reinterpret_cast<const char*>(data), size);
  const std::vector<std::string> phrases = {"chair", "pillow"};
  const std::vector<sonar::core::BoxPx> boxes = {{0, 0, 3, 2}, {2, 1, 8, 6}};
  const auto chat = parseChatResponse(input);
  if (chat.ok() && !(chat.value->score >= 0.0 && chat.value->score <= 1.0)) std::abort();
  const auto det = parseDetectResponse(input, phrases, 8, 6);
  if (det.ok() != det.error.empty()) std::abort();
  const auto seg = parseSegmentResponse(input, boxes);
  if (seg.ok() && seg.value->size() != boxes.size()) std::abort();
  parseDetectRequest(input);
  parseSegmentRequest(input);
  parseChatRequest(input);
  return 0;
}
