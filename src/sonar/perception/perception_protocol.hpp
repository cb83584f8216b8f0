#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "sonar/core/detection.hpp"
#include "sonar/core/image.hpp"

/// The JSON messages of the perception services (docs/perception-protocol.md): the detector's
/// `POST /detect` and `POST /segment`, and the VLM's OpenAI-compatible
/// `POST /v1/chat/completions`. Everything here is pure (no I/O, no clock) so it can be unit
/// tested and fuzzed; parsers never throw and report malformed input as an error string.
namespace sonar::perception {

/// A parse result: the value, or why the text was rejected.
template <typename T>
struct Parsed {
  std::optional<T> value;
  std::string error;  ///< Non-empty exactly when value is empty.

  static Parsed fail(std::string why) { return {std::nullopt, std::move(why)}; }
  bool ok() const { return value.has_value(); }
};

/// SIMULATION-ONLY ground truth of a frame, carried so that `sonar serve-perception` can run the
/// simulated backends remotely and reproduce in-process results exactly. A real service ignores
/// it. Images are full-frame (width × height of the request's image); empty ones are omitted.
struct SimulationFields {
  std::uint64_t seed = 0;  ///< The seed the client's reset() received.
  int step = 0;            ///< Observation::step.
  core::ImageI32 object_id, object_label, room_type;
  core::ImageF32 depth;            ///< [m]
  std::vector<int> prompt_labels;  ///< Detector: label id of each caption phrase, same order.
  int target_label = -1;           ///< VLM: the target's label id.
};

/// `POST /detect`: boxes of the caption's phrases in the image (GroundingDINO).
struct DetectRequest {
  std::string image_jpeg;  ///< JPEG bytes (base64 on the wire).
  int width = 0, height = 0;
  std::vector<std::string> phrases;  ///< One per category, e.g. "chair", "pillow".
  double box_threshold = 0.35, text_threshold = 0.25;
  std::string sim_json;                 ///< Built requests: simulationJson() text, or empty.
  std::optional<SimulationFields> sim;  ///< Parsed requests: the "sim" field, if any.
};

/// `POST /segment`: one mask per box (Mobile-SAM prompted with boxes).
struct SegmentRequest {
  std::string image_jpeg;
  int width = 0, height = 0;
  std::vector<core::BoxPx> boxes;
  std::string sim_json;  ///< As in DetectRequest.
  std::optional<SimulationFields> sim;
};

/// `POST /v1/chat/completions`: the frame and a yes/no question, one answer token.
struct ChatRequest {
  std::string model;
  std::string prompt;  ///< The question with the target filled in.
  std::string image_jpeg;
  int top_logprobs = 10;
  std::string sim_json;                 ///< Sent as the top-level field "sonar_sim".
  std::optional<SimulationFields> sim;  ///< Parsed from "sonar_sim".
};

/// The phrase a category is asked as: its synonym when `synonyms` (category name → phrase)
/// has one, else its name with '_' read as a space ("chest_of_drawers" → "chest of drawers").
std::string categoryPhrase(int label, const std::map<std::string, std::string>& synonyms);

/// One box of a detect response. `phrase` indexes the request's phrases.
struct BoxDetection {
  int phrase = -1;
  double score = 0.0;  ///< In [0, 1].
  core::BoxPx box;
};

/// The JSON text of the simulation fields (images gzip-compressed, base64), built once per
/// frame and spliced into each request that carries it.
std::string simulationJson(const SimulationFields& sim);

/// Request bodies; each carries request.sim_json when it is not empty.
std::string detectRequestJson(const DetectRequest& request);
std::string segmentRequestJson(const SegmentRequest& request);
std::string chatRequestJson(const ChatRequest& request);

Parsed<DetectRequest> parseDetectRequest(const std::string& body);
Parsed<SegmentRequest> parseSegmentRequest(const std::string& body);
Parsed<ChatRequest> parseChatRequest(const std::string& body);

/// Detect response: {"detections": [{"label", "score", "box": [x0, y0, x1, y1]}]}.
std::string detectResponseJson(const std::vector<BoxDetection>& boxes,
                               const std::vector<std::string>& phrases);
/// Rejects unknown labels, scores outside [0, 1] and non-finite boxes; boxes are rounded to
/// pixels and clipped to width × height, and a box left empty by clipping is dropped.
Parsed<std::vector<BoxDetection>> parseDetectResponse(const std::string& body,
                                                      const std::vector<std::string>& phrases,
                                                      int width, int height);

/// Segment response: {"masks": [{"rle": [...]}]}, one per request box, in order.
std::string segmentResponseJson(const std::vector<core::Image<std::uint8_t>>& masks);
/// Rejects a mask count other than boxes.size() and run lengths not summing to the box area.
Parsed<std::vector<core::Image<std::uint8_t>>> parseSegmentResponse(
    const std::string& body, const std::vector<core::BoxPx>& boxes);

/// The VLM's answer: S and whether it came from log-probabilities or from the answer text.
struct ChatScore {
  double score = 0.0;
  bool from_logprobs = false;
};
/// Chat response in OpenAI format whose answer has the log-odds `logit` of "Yes" against "No"
/// (the simulated server's reply): the answer token and top_logprobs from logprobsForLogit().
std::string chatResponseJson(const std::string& model, double logit);
/// S = P(yes) / (P(yes) + P(no)) from choices[0].logprobs.content[0].top_logprobs (tokens
/// compared by their first word, case-insensitively, so " Yes", "yes." and "YES" are one
/// answer; several tokens of one answer add up); with only one answer among them S is 1 or 0;
/// with neither, 1 or 0 from the answer text ("Yes, ..." / "no"); anything else is rejected.
Parsed<ChatScore> parseChatResponse(const std::string& body);

/// P(yes) / (P(yes) + P(no)) = 1 / (1 + exp(logprob_no − logprob_yes)).
double yesShare(double logprob_yes, double logprob_no);
/// Log-probabilities (yes, no), both ≤ 0 and one of them 0, whose difference is exactly the
/// logit, so yesShare() gives 1 / (1 + exp(−logit)) bit for bit: a simulated score survives
/// the chat protocol unchanged.
std::pair<double, double> logprobsForLogit(double logit);

/// Run-length encoding of a 0/1 mask, row-major, starting with a run of zeros (maybe empty).
std::vector<int> maskToRle(const core::Image<std::uint8_t>& mask);
/// Inverse of maskToRle; nullopt when a run is negative or the runs do not sum to w × h.
std::optional<core::Image<std::uint8_t>> maskFromRle(const std::vector<long long>& runs, int width,
                                                     int height);

}  // namespace sonar::perception
