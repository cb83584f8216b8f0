#include "sonar/perception/perception_protocol.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "sonar/core/categories.hpp"
#include "sonar/core/error.hpp"
#include "sonar/core/gzip_io.hpp"
#include "sonar/core/json_reader.hpp"
#include "sonar/perception/base64.hpp"

namespace sonar::perception {

namespace {

using nlohmann::json;

/// Thrown inside the parsers only; every public parser turns it into Parsed::error.
struct Reject : std::runtime_error {
  using std::runtime_error::runtime_error;
};

constexpr int kMaxImageSide = 16384;
constexpr char kJpegDataUrl[] = "data:image/jpeg;base64,";

const json& member(const json& object, const std::string& key) {
  if (!object.is_object()) throw Reject("expected an object holding '" + key + "'");
  const auto it = object.find(key);
  if (it == object.end()) throw Reject("missing '" + key + "'");
  return *it;
}

double number(const json& value, const std::string& what) {
  if (!value.is_number()) throw Reject(what + ": expected a number");
  const double v = value.get<double>();
  if (!std::isfinite(v)) throw Reject(what + ": not finite");
  return v;
}

long long integer(const json& value, const std::string& what, long long lo, long long hi) {
  if (!value.is_number_integer()) throw Reject(what + ": expected an integer");
  const auto v = core::integerIn(value, lo, hi);
  if (!v) throw Reject(what + ": out of range");
  return *v;
}

const std::string& text(const json& value, const std::string& what) {
  if (!value.is_string()) throw Reject(what + ": expected a string");
  return value.get_ref<const std::string&>();
}

const json::array_t& array(const json& value, const std::string& what) {
  if (!value.is_array()) throw Reject(what + ": expected an array");
  return value.get_ref<const json::array_t&>();
}

std::string decodeBase64(const json& value, const std::string& what) {
  auto bytes = base64Decode(text(value, what));
  if (!bytes) throw Reject(what + ": not valid base64");
  return std::move(*bytes);
}

/// Runs a parser over the JSON text; malformed JSON and Reject become the error.
template <typename T, typename F>
Parsed<T> guarded(const std::string& body, F&& parse) {
  const json j = json::parse(body, nullptr, false);
  if (j.is_discarded()) return Parsed<T>::fail("not valid JSON");
  try {
    return {parse(j), ""};
  } catch (const Reject& e) {
    return Parsed<T>::fail(e.what());
  } catch (const json::exception& e) {
    return Parsed<T>::fail(e.what());
  } catch (const core::InputError& e) {  // a corrupt gzip stream in the simulation fields
    return Parsed<T>::fail(e.what());
  }
}

// --- simulation-only images: base64(gzip(little-endian 32-bit values)) ---

template <typename T>
std::string packImage(const core::Image<T>& image) {
  static_assert(sizeof(T) == 4, "32-bit pixels only");
  std::string raw(image.data.size() * sizeof(T), '\0');
  std::memcpy(raw.data(), image.data.data(), raw.size());
  return base64Encode(core::gzipCompress(raw, 1));  // per frame: speed over size
}

template <typename T>
core::Image<T> unpackImage(const json& value, const std::string& what, int width, int height) {
  const std::string raw = core::gzipDecompress(decodeBase64(value, what), what);
  const std::size_t pixels = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  if (raw.size() != pixels * sizeof(T))
    throw Reject(what + ": expected " + std::to_string(width) + " x " + std::to_string(height) +
                 " 32-bit pixels");
  core::Image<T> image;
  image.width = width;
  image.height = height;
  image.data.resize(pixels);
  std::memcpy(image.data.data(), raw.data(), raw.size());
  return image;
}

json simObject(const SimulationFields& s) {
  json j = {{"seed", s.seed}, {"step", s.step}};
  // The images' size travels with them (the chat API has no width and height fields).
  for (const auto* image : {&s.object_id, &s.object_label, &s.room_type}) {
    if (!image->empty()) j["width"] = image->width, j["height"] = image->height;
  }
  if (!s.depth.empty()) j["width"] = s.depth.width, j["height"] = s.depth.height;
  if (!s.object_id.empty()) j["object_id"] = packImage(s.object_id);
  if (!s.object_label.empty()) j["object_label"] = packImage(s.object_label);
  if (!s.room_type.empty()) j["room_type"] = packImage(s.room_type);
  if (!s.depth.empty()) j["depth"] = packImage(s.depth);
  if (!s.prompt_labels.empty()) j["prompt_labels"] = s.prompt_labels;
  if (s.target_label >= 0) j["target_label"] = s.target_label;
  return j;
}

template <typename T>
void readImage(const json& j, const char* key, int width, int height, core::Image<T>& image) {
  if (j.contains(key)) image = unpackImage<T>(j[key], std::string("sim.") + key, width, height);
}

SimulationFields parseSim(const json& j) {
  SimulationFields s;
  int width = 0, height = 0;
  if (j.contains("width") || j.contains("height")) {
    width = static_cast<int>(integer(member(j, "width"), "sim.width", 1, kMaxImageSide));
    height = static_cast<int>(integer(member(j, "height"), "sim.height", 1, kMaxImageSide));
  }
  const json& seed = member(j, "seed");
  if (!seed.is_number_unsigned() && !(seed.is_number_integer() && seed.get<long long>() >= 0))
    throw Reject("sim.seed: expected a non-negative integer");
  s.seed = seed.get<std::uint64_t>();
  s.step = static_cast<int>(integer(member(j, "step"), "sim.step", 0, 1 << 30));
  readImage(j, "object_id", width, height, s.object_id);
  readImage(j, "object_label", width, height, s.object_label);
  readImage(j, "room_type", width, height, s.room_type);
  readImage(j, "depth", width, height, s.depth);
  if (j.contains("prompt_labels")) {
    for (const json& l : array(j["prompt_labels"], "sim.prompt_labels"))
      s.prompt_labels.push_back(static_cast<int>(integer(l, "sim.prompt_labels[]", 0, 1 << 20)));
  }
  if (j.contains("target_label"))
    s.target_label = static_cast<int>(integer(j["target_label"], "sim.target_label", 0, 1 << 20));
  return s;
}

std::optional<SimulationFields> optionalSim(const json& j, const char* key) {
  if (!j.contains(key) || j[key].is_null()) return std::nullopt;
  return parseSim(j[key]);
}

// --- shared pieces of the detector requests ---

json imageJson(const std::string& jpeg, int width, int height) {
  return {{"image", base64Encode(jpeg)}, {"width", width}, {"height", height}};
}

/// Reads the fields /detect and /segment requests share: the frame and the simulation fields.
template <typename Request>
void parseFrame(const json& j, Request& r) {
  r.image_jpeg = decodeBase64(member(j, "image"), "image");
  r.width = static_cast<int>(integer(member(j, "width"), "width", 1, kMaxImageSide));
  r.height = static_cast<int>(integer(member(j, "height"), "height", 1, kMaxImageSide));
  r.sim = optionalSim(j, "sim");
}

json boxJson(const core::BoxPx& b) { return json::array({b.x0, b.y0, b.x1, b.y1}); }

core::BoxPx parsePixelBox(const json& value, int width, int height) {
  const auto& a = array(value, "boxes[]");
  if (a.size() != 4) throw Reject("boxes[]: expected [x0, y0, x1, y1]");
  const core::BoxPx b{static_cast<int>(integer(a[0], "boxes[]", 0, width)),
                      static_cast<int>(integer(a[1], "boxes[]", 0, height)),
                      static_cast<int>(integer(a[2], "boxes[]", 0, width)),
                      static_cast<int>(integer(a[3], "boxes[]", 0, height))};
  if (b.empty()) throw Reject("boxes[]: empty box");
  return b;
}

/// A box in image pixels from a response: rounded, then clipped to the image.
core::BoxPx parseResponseBox(const json& value, int width, int height) {
  const auto& a = array(value, "box");
  if (a.size() != 4) throw Reject("box: expected [x0, y0, x1, y1]");
  int v[4];
  const int limit[4] = {width, height, width, height};
  for (int k = 0; k < 4; ++k) {
    const double d = number(a[k], "box");
    if (std::abs(d) > 1e7) throw Reject("box: coordinate out of range");
    v[k] = std::clamp(static_cast<int>(std::floor(d + 0.5)), 0, limit[k]);
  }
  return {v[0], v[1], v[2], v[3]};
}

/// Lower case, without surrounding spaces, punctuation and SentencePiece/BPE space marks.
std::string normalisedAnswer(const std::string& token) {
  std::string t;
  for (unsigned char ch : token) {
    if (std::isalpha(ch))
      t.push_back(static_cast<char>(std::tolower(ch)));
    else if (!t.empty())
      break;  // the first word only
  }
  return t;
}

double logprob(const json& entry) {
  const double l = number(member(entry, "logprob"), "logprob");
  if (l > 1e-6) throw Reject("logprob: above 0");
  return std::min(l, 0.0);
}

/// log(sum of exp) of one answer's log-probabilities; exactly the value for a single token.
double logSumExp(const std::vector<double>& logprobs) {
  const double top = *std::max_element(logprobs.begin(), logprobs.end());
  double sum = 0.0;
  for (const double l : logprobs) sum += std::exp(l - top);
  return top + std::log(sum);
}

/// S from the first answer token's top_logprobs (or the token itself when the list is empty).
std::optional<double> scoreFromLogprobs(const json& choice) {
  if (!choice.contains("logprobs") || choice["logprobs"].is_null()) return std::nullopt;
  const json& logprobs = choice["logprobs"];
  if (!logprobs.contains("content") || logprobs["content"].is_null()) return std::nullopt;
  const auto& content = array(logprobs["content"], "logprobs.content");
  if (content.empty()) return std::nullopt;
  const json& first = content.front();
  json::array_t entries{first};
  if (first.contains("top_logprobs") && !array(first["top_logprobs"], "top_logprobs").empty())
    entries = first["top_logprobs"].get_ref<const json::array_t&>();
  std::vector<double> yes, no;
  for (const json& entry : entries) {
    const std::string answer = normalisedAnswer(text(member(entry, "token"), "token"));
    if (answer == "yes") yes.push_back(logprob(entry));
    if (answer == "no") no.push_back(logprob(entry));
  }
  if (yes.empty() && no.empty()) return std::nullopt;
  if (yes.empty() || no.empty()) return yes.empty() ? 0.0 : 1.0;
  return yesShare(logSumExp(yes), logSumExp(no));
}

/// Appends "key": raw_json to a dumped JSON object (the raw text is already valid JSON).
std::string withField(std::string object, const char* key, const std::string& raw_json) {
  if (raw_json.empty()) return object;
  object.pop_back();  // the closing brace
  return object + ",\"" + key + "\":" + raw_json + "}";
}

}  // namespace

std::string simulationJson(const SimulationFields& sim) { return simObject(sim).dump(); }

std::string categoryPhrase(int label, const std::map<std::string, std::string>& synonyms) {
  const std::string& name = core::objectLabels().at(static_cast<std::size_t>(label));
  const auto it = synonyms.find(name);
  if (it != synonyms.end()) return it->second;
  std::string phrase = name;
  std::replace(phrase.begin(), phrase.end(), '_', ' ');
  return phrase;
}

// --- requests ---

std::string detectRequestJson(const DetectRequest& r) {
  json j = imageJson(r.image_jpeg, r.width, r.height);
  std::string caption;
  for (const auto& p : r.phrases) caption += p + " . ";
  if (!caption.empty()) caption.pop_back();
  j["caption"] = caption;  // GroundingDINO's "a . b . c ." form, for services that want it
  j["categories"] = r.phrases;
  j["box_threshold"] = r.box_threshold;
  j["text_threshold"] = r.text_threshold;
  return withField(j.dump(), "sim", r.sim_json);
}

std::string segmentRequestJson(const SegmentRequest& r) {
  json j = imageJson(r.image_jpeg, r.width, r.height);
  j["boxes"] = json::array();
  for (const auto& b : r.boxes) j["boxes"].push_back(boxJson(b));
  return withField(j.dump(), "sim", r.sim_json);
}

std::string chatRequestJson(const ChatRequest& r) {
  json content = json::array();
  content.push_back(
      {{"type", "image_url"}, {"image_url", {{"url", kJpegDataUrl + base64Encode(r.image_jpeg)}}}});
  content.push_back({{"type", "text"}, {"text", r.prompt}});
  json j = {
      {"model", r.model}, {"messages", json::array({{{"role", "user"}, {"content", content}}})},
      {"max_tokens", 1},  {"temperature", 0.0},
      {"logprobs", true}, {"top_logprobs", r.top_logprobs}};
  return withField(j.dump(), "sonar_sim", r.sim_json);
}

Parsed<DetectRequest> parseDetectRequest(const std::string& body) {
  return guarded<DetectRequest>(body, [](const json& j) {
    DetectRequest r;
    parseFrame(j, r);
    for (const json& p : array(member(j, "categories"), "categories"))
      r.phrases.push_back(text(p, "categories[]"));
    if (j.contains("box_threshold")) r.box_threshold = number(j["box_threshold"], "box_threshold");
    if (j.contains("text_threshold"))
      r.text_threshold = number(j["text_threshold"], "text_threshold");
    return r;
  });
}

Parsed<SegmentRequest> parseSegmentRequest(const std::string& body) {
  return guarded<SegmentRequest>(body, [](const json& j) {
    SegmentRequest r;
    parseFrame(j, r);
    for (const json& b : array(member(j, "boxes"), "boxes"))
      r.boxes.push_back(parsePixelBox(b, r.width, r.height));
    return r;
  });
}

Parsed<ChatRequest> parseChatRequest(const std::string& body) {
  return guarded<ChatRequest>(body, [](const json& j) {
    ChatRequest r;
    if (j.contains("model")) r.model = text(j["model"], "model");
    if (j.contains("top_logprobs"))
      r.top_logprobs = static_cast<int>(integer(j["top_logprobs"], "top_logprobs", 0, 100));
    const auto& messages = array(member(j, "messages"), "messages");
    if (messages.empty()) throw Reject("messages: empty");
    for (const json& part : array(member(messages.back(), "content"), "content")) {
      const std::string& type = text(member(part, "type"), "content[].type");
      if (type == "text") r.prompt = text(member(part, "text"), "content[].text");
      if (type != "image_url") continue;
      const std::string& url = text(member(member(part, "image_url"), "url"), "image_url.url");
      if (url.rfind(kJpegDataUrl, 0) != 0) throw Reject("image_url.url: expected a JPEG data URL");
      auto jpeg = base64Decode(url.substr(std::strlen(kJpegDataUrl)));
      if (!jpeg) throw Reject("image_url.url: not valid base64");
      r.image_jpeg = std::move(*jpeg);
    }
    if (r.image_jpeg.empty()) throw Reject("messages: no image");
    r.sim = optionalSim(j, "sonar_sim");
    return r;
  });
}

// --- responses ---

std::string detectResponseJson(const std::vector<BoxDetection>& boxes,
                               const std::vector<std::string>& phrases) {
  json list = json::array();
  for (const auto& b : boxes) {
    list.push_back({{"label", phrases.at(static_cast<std::size_t>(b.phrase))},
                    {"score", b.score},
                    {"box", boxJson(b.box)}});
  }
  return json({{"detections", list}}).dump();
}

Parsed<std::vector<BoxDetection>> parseDetectResponse(const std::string& body,
                                                      const std::vector<std::string>& phrases,
                                                      int width, int height) {
  return guarded<std::vector<BoxDetection>>(body, [&](const json& j) {
    std::vector<BoxDetection> out;
    for (const json& d : array(member(j, "detections"), "detections")) {
      BoxDetection b;
      const std::string& label = text(member(d, "label"), "label");
      const auto it = std::find(phrases.begin(), phrases.end(), label);
      if (it == phrases.end()) throw Reject("label: not one of the request's categories");
      b.phrase = static_cast<int>(it - phrases.begin());
      b.score = number(member(d, "score"), "score");
      if (b.score < 0.0 || b.score > 1.0) throw Reject("score: outside [0, 1]");
      b.box = parseResponseBox(member(d, "box"), width, height);
      if (!b.box.empty()) out.push_back(b);
    }
    return out;
  });
}

std::string segmentResponseJson(const std::vector<core::Image<std::uint8_t>>& masks) {
  json list = json::array();
  for (const auto& m : masks) list.push_back({{"rle", maskToRle(m)}});
  return json({{"masks", list}}).dump();
}

Parsed<std::vector<core::Image<std::uint8_t>>> parseSegmentResponse(
    const std::string& body, const std::vector<core::BoxPx>& boxes) {
  return guarded<std::vector<core::Image<std::uint8_t>>>(body, [&](const json& j) {
    const auto& masks = array(member(j, "masks"), "masks");
    if (masks.size() != boxes.size()) throw Reject("masks: expected one per box");
    std::vector<core::Image<std::uint8_t>> out;
    for (std::size_t i = 0; i < masks.size(); ++i) {
      std::vector<long long> runs;
      for (const json& n : array(member(masks[i], "rle"), "rle"))
        runs.push_back(integer(n, "rle[]", 0, std::numeric_limits<int>::max()));
      auto mask = maskFromRle(runs, boxes[i].width(), boxes[i].height());
      if (!mask) throw Reject("rle: runs do not cover the box");
      out.push_back(std::move(*mask));
    }
    return out;
  });
}

std::string chatResponseJson(const std::string& model, double logit) {
  const auto [logprob_yes, logprob_no] = logprobsForLogit(logit);
  const bool yes = logprob_yes >= logprob_no;
  const json top = json::array(
      {{{"token", "Yes"}, {"logprob", logprob_yes}}, {{"token", "No"}, {"logprob", logprob_no}}});
  const json token = {{"token", yes ? "Yes" : "No"},
                      {"logprob", yes ? logprob_yes : logprob_no},
                      {"top_logprobs", top}};
  const json choice = {{"index", 0},
                       {"message", {{"role", "assistant"}, {"content", yes ? "Yes" : "No"}}},
                       {"logprobs", {{"content", json::array({token})}}},
                       {"finish_reason", "length"}};
  return json({{"object", "chat.completion"}, {"model", model}, {"choices", json::array({choice})}})
      .dump();
}

Parsed<ChatScore> parseChatResponse(const std::string& body) {
  return guarded<ChatScore>(body, [](const json& j) {
    const auto& choices = array(member(j, "choices"), "choices");
    if (choices.empty()) throw Reject("choices: empty");
    if (const auto s = scoreFromLogprobs(choices.front())) return ChatScore{*s, true};
    const json& message = member(choices.front(), "message");
    const std::string answer = normalisedAnswer(text(member(message, "content"), "content"));
    if (answer == "yes") return ChatScore{1.0, false};
    if (answer == "no") return ChatScore{0.0, false};
    throw Reject("the answer is neither yes nor no");
  });
}

double yesShare(double logprob_yes, double logprob_no) {
  return 1.0 / (1.0 + std::exp(logprob_no - logprob_yes));
}

std::pair<double, double> logprobsForLogit(double logit) {
  // Subtracting 0 is exact, so logprob_no − logprob_yes is exactly −logit.
  return logit >= 0.0 ? std::pair<double, double>{0.0, -logit}
                      : std::pair<double, double>{logit, 0.0};
}

std::vector<int> maskToRle(const core::Image<std::uint8_t>& mask) {
  std::vector<int> runs;
  std::uint8_t current = 0;
  int length = 0;
  for (const std::uint8_t v : mask.data) {
    const std::uint8_t bit = v != 0;
    if (bit != current) {
      runs.push_back(length);
      current = bit;
      length = 0;
    }
    ++length;
  }
  runs.push_back(length);
  return runs;
}

std::optional<core::Image<std::uint8_t>> maskFromRle(const std::vector<long long>& runs, int width,
                                                     int height) {
  const long long area = static_cast<long long>(width) * height;
  long long total = 0;
  for (const long long r : runs) {
    if (r < 0 || r > area - total) return std::nullopt;
    total += r;
  }
  if (total != area || width <= 0 || height <= 0) return std::nullopt;
  core::Image<std::uint8_t> mask(width, height, 1, 0);
  std::size_t at = 0;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const auto n = static_cast<std::size_t>(runs[i]);
    if (i % 2 == 1) std::fill_n(mask.data.begin() + static_cast<std::ptrdiff_t>(at), n, 1);
    at += n;
  }
  return mask;
}

}  // namespace sonar::perception
