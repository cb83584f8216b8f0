#include "sonar/perception/http_backends.hpp"

#include <chrono>
#include <string_view>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "sonar/core/categories.hpp"
#include "sonar/core/error.hpp"
#include "sonar/perception/perception_protocol.hpp"

namespace sonar::perception {

namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

/// The frame as JPEG bytes (OpenCV wants BGR); empty when encoding fails.
std::string encodeJpeg(const core::ImageRgb8& rgb, int quality) {
  if (rgb.empty() || rgb.channels != 3) return {};
  const cv::Mat view(rgb.height, rgb.width, CV_8UC3, const_cast<std::uint8_t*>(rgb.data.data()));
  cv::Mat bgr;
  cv::cvtColor(view, bgr, cv::COLOR_RGB2BGR);
  std::vector<std::uint8_t> bytes;
  if (!cv::imencode(".jpg", bgr, bytes, {cv::IMWRITE_JPEG_QUALITY, quality})) return {};
  return std::string(bytes.begin(), bytes.end());
}

/// The simulation-only fields a backend's simulated twin reads (DESIGN.md §3: ground truth
/// travels only to simulated perception).
SimulationFields simulationFields(const core::Observation& obs, std::uint64_t seed) {
  SimulationFields sim;
  sim.seed = seed;
  sim.step = obs.step;
  return sim;
}

/// The depth where the frame shows an object, 0 elsewhere: all the simulated detector reads,
/// and it compresses far better than the whole depth image (a frame is sent every step).
core::ImageF32 depthOnObjects(const core::Observation& obs) {
  core::ImageF32 depth = obs.depth;
  const auto& ids = obs.ground_truth.object_id.data;
  if (depth.data.size() != ids.size()) return depth;
  for (std::size_t i = 0; i < ids.size(); ++i) {
    if (ids[i] < 0) depth.data[i] = 0.0f;
  }
  return depth;
}

template <typename Result>
Result failure(core::PerceptionStatus status, std::string error) {
  Result r;
  r.status = status;
  r.error = std::move(error);
  return r;
}

}  // namespace

std::map<std::string, std::string> defaultSynonyms() {
  return {{"cushion", "pillow"},
          {"chest_of_drawers", "nightstand"},
          {"tv_monitor", "tv"},
          {"gym_equipment", "exercise machine"},
          {"plant", "potted plant"}};
}

void checkSynonyms(const std::map<std::string, std::string>& synonyms, const std::string& source) {
  for (const auto& [name, phrase] : synonyms) {
    if (!core::labelId(name)) throw core::InputError(source, name, "unknown category");
    if (phrase.empty()) throw core::InputError(source, name, "empty phrase");
  }
  std::map<std::string, std::string> asked;  // phrase → category
  for (const int label : core::allLabelIds()) {
    const std::string phrase = categoryPhrase(label, synonyms);
    const std::string& name = core::objectLabels()[static_cast<std::size_t>(label)];
    const auto [it, fresh] = asked.emplace(phrase, name);
    if (!fresh) {
      throw core::InputError(source, synonyms.count(name) ? name : it->second,
                             "'" + phrase + "' would ask for two categories");
    }
  }
}

// --- detector ---

HttpDetector::HttpDetector(const HttpDetectorConfig& config)
    : config_(config), transport_(config.service) {}

void HttpDetector::reset(std::uint64_t seed) {
  seed_ = seed;
  transport_.resetBreaker();  // a restarted service gets a chance every episode
}

DetectionResult HttpDetector::detect(const core::Observation& obs,
                                     const std::vector<int>& prompt_labels) {
  const auto t0 = Clock::now();
  DetectionResult result = fetch(obs, prompt_labels);
  if (result.status != core::PerceptionStatus::kOk) result.detections.clear();
  result.latency_ms = msSince(t0);
  return result;
}

DetectRequest HttpDetector::detectRequest(const core::Observation& obs,
                                          const std::vector<int>& labels) const {
  DetectRequest req;
  req.image_jpeg = encodeJpeg(obs.rgb, config_.frame.jpeg_quality);
  req.width = obs.rgb.width;
  req.height = obs.rgb.height;
  for (const int l : labels) req.phrases.push_back(categoryPhrase(l, config_.frame.synonyms));
  req.box_threshold = config_.box_threshold;
  req.text_threshold = config_.text_threshold;
  if (config_.frame.simulation_fields && !obs.ground_truth.object_id.empty()) {
    SimulationFields sim = simulationFields(obs, seed_);
    sim.object_id = obs.ground_truth.object_id;
    sim.object_label = obs.ground_truth.object_label;
    sim.depth = depthOnObjects(obs);
    sim.prompt_labels = labels;
    req.sim_json = simulationJson(sim);
  }
  return req;
}

DetectionResult HttpDetector::fetch(const core::Observation& obs, const std::vector<int>& labels) {
  using core::PerceptionStatus;
  DetectRequest req = detectRequest(obs, labels);
  if (req.image_jpeg.empty())
    return failure<DetectionResult>(PerceptionStatus::kUnavailable, "no RGB frame to send");
  const HttpReply reply = transport_.post("/detect", detectRequestJson(req));
  if (reply.status != PerceptionStatus::kOk)
    return failure<DetectionResult>(reply.status, reply.error);
  const auto boxes = parseDetectResponse(reply.body, req.phrases, req.width, req.height);
  if (!boxes.ok())
    return failure<DetectionResult>(PerceptionStatus::kBadResponse, "/detect: " + boxes.error);
  if (boxes.value->empty()) return {};
  SegmentRequest seg;
  seg.image_jpeg = std::move(req.image_jpeg);
  seg.width = req.width;
  seg.height = req.height;
  for (const auto& b : *boxes.value) seg.boxes.push_back(b.box);
  seg.sim_json = std::move(req.sim_json);
  return segment(seg, *boxes.value, labels);
}

DetectionResult HttpDetector::segment(const SegmentRequest& seg,
                                      const std::vector<BoxDetection>& boxes,
                                      const std::vector<int>& labels) {
  using core::PerceptionStatus;
  const HttpReply reply = transport_.post("/segment", segmentRequestJson(seg));
  if (reply.status != PerceptionStatus::kOk)
    return failure<DetectionResult>(reply.status, reply.error);
  auto masks = parseSegmentResponse(reply.body, seg.boxes);
  if (!masks.ok())
    return failure<DetectionResult>(PerceptionStatus::kBadResponse, "/segment: " + masks.error);
  DetectionResult result;
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    core::Detection d;
    d.label = labels[static_cast<std::size_t>(boxes[i].phrase)];
    d.confidence = boxes[i].score;
    d.box = boxes[i].box;
    d.mask = std::move((*masks.value)[i]);
    result.detections.push_back(std::move(d));
  }
  return result;
}

// --- VLM ---

HttpVlm::HttpVlm(const HttpVlmConfig& config) : config_(config), transport_(config.service) {}

void HttpVlm::reset(std::uint64_t seed) {
  seed_ = seed;
  transport_.resetBreaker();
}

VlmResult HttpVlm::score(const core::Observation& obs, int target_label) {
  const auto t0 = Clock::now();
  VlmResult result = fetch(obs, target_label);
  result.latency_ms = msSince(t0);
  return result;
}

VlmResult HttpVlm::fetch(const core::Observation& obs, int target_label) {
  using core::PerceptionStatus;
  if (target_label < 0 || static_cast<std::size_t>(target_label) >= core::objectLabels().size())
    return failure<VlmResult>(PerceptionStatus::kUnavailable, "unknown target");
  ChatRequest req;
  req.model = config_.model;
  req.prompt = config_.prompt;
  const std::string phrase = categoryPhrase(target_label, config_.frame.synonyms);
  constexpr std::string_view kSlot = "{target}";
  for (std::size_t at = 0; (at = req.prompt.find(kSlot, at)) != std::string::npos;
       at += phrase.size())
    req.prompt.replace(at, kSlot.size(), phrase);
  req.top_logprobs = config_.top_logprobs;
  req.image_jpeg = encodeJpeg(obs.rgb, config_.frame.jpeg_quality);
  if (req.image_jpeg.empty())
    return failure<VlmResult>(PerceptionStatus::kUnavailable, "no RGB frame to send");
  if (config_.frame.simulation_fields && !obs.ground_truth.object_label.empty()) {
    SimulationFields sim = simulationFields(obs, seed_);
    sim.object_label = obs.ground_truth.object_label;
    sim.room_type = obs.ground_truth.room_type;
    sim.target_label = target_label;
    req.sim_json = simulationJson(sim);
  }
  const HttpReply reply = transport_.post("/v1/chat/completions", chatRequestJson(req));
  if (reply.status != PerceptionStatus::kOk) return failure<VlmResult>(reply.status, reply.error);
  const auto answer = parseChatResponse(reply.body);
  if (!answer.ok())
    return failure<VlmResult>(PerceptionStatus::kBadResponse, "chat: " + answer.error);
  VlmResult result;
  result.score = answer.value->score;
  return result;
}

}  // namespace sonar::perception
