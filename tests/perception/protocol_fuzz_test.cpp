// Seeded random-mutation fuzzing of every parser of the perception protocol: valid messages are
// mutated (bytes flipped, inserted, deleted, duplicated, JSON tokens spliced in, truncated) and
// each parser must return a value or an error, never crash or throw, and what it accepts must
// be well-formed. SONAR_FUZZ_INPUTS overrides the number of inputs (default 120 000).

#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <functional>

#include "sonar/core/rng.hpp"
#include "sonar/perception/perception_protocol.hpp"
#include "test_util.hpp"

namespace sonar::perception {
namespace {

constexpr int kWidth = 8, kHeight = 6;

std::vector<std::string> seedCorpus() {
  SimulationFields sim;
  sim.seed = 12345;
  sim.step = 7;
  sim.object_id = core::ImageI32(kWidth, kHeight, 1, -1);
  sim.object_label = core::ImageI32(kWidth, kHeight, 1, 2);
  sim.room_type = core::ImageI32(kWidth, kHeight, 1, 1);
  sim.depth = core::ImageF32(kWidth, kHeight, 1, 1.5f);
  sim.prompt_labels = {0, 4};
  sim.target_label = 4;
  const std::string sim_json = simulationJson(sim);
  DetectRequest det;
  det.image_jpeg = "\xff\xd8 tiny";
  det.width = kWidth;
  det.height = kHeight;
  det.phrases = {"chair", "pillow"};
  det.sim_json = sim_json;
  SegmentRequest seg;
  seg.image_jpeg = det.image_jpeg;
  seg.width = kWidth;
  seg.height = kHeight;
  seg.boxes = {{0, 0, 3, 2}, {2, 1, 8, 6}};
  seg.sim_json = sim_json;
  ChatRequest chat;
  chat.model = "m";
  chat.prompt = "Seems like there is a pillow ahead. Is that true? Answer yes or no.";
  chat.image_jpeg = det.image_jpeg;
  chat.sim_json = sim_json;
  core::Image<std::uint8_t> a(3, 2, 1, 1), b(6, 5, 1, 0);
  b.at(2, 3) = 1;
  return {detectRequestJson(det),
          segmentRequestJson(seg),
          chatRequestJson(chat),
          detectResponseJson({{0, 0.7, {0, 0, 3, 2}}, {1, 0.4, {2, 1, 8, 6}}}, det.phrases),
          segmentResponseJson({a, b}),
          chatResponseJson("m", 0.3),
          R"({"choices":[{"message":{"content":"Yes"},"logprobs":{"content":[{"token":"Yes",)"
          R"("logprob":-0.2,"top_logprobs":[{"token":" yes","logprob":-0.2},)"
          R"({"token":"No","logprob":-1.9}]}]}}]})"};
}

std::string mutate(std::string s, core::Rng& rng) {
  static const char* kTokens[] = {"{",
                                  "}",
                                  "[",
                                  "]",
                                  "\"",
                                  ":",
                                  ",",
                                  "-1",
                                  "0",
                                  "1e309",
                                  "null",
                                  "true",
                                  "\"\\u0000\"",
                                  "1.5",
                                  "[]",
                                  "{}",
                                  "\"yes\"",
                                  "-0",
                                  "18446744073709551616",
                                  "\\",
                                  "=",
                                  "\"AAAA\""};
  const int edits = rng.uniformInt(1, 4);
  for (int e = 0; e < edits; ++e) {
    const int n = static_cast<int>(s.size());
    const int at = n == 0 ? 0 : rng.uniformInt(0, n - 1);
    switch (rng.uniformInt(0, 5)) {
      case 0:  // flip a byte
        if (n > 0) s[static_cast<std::size_t>(at)] = static_cast<char>(rng.uniformInt(0, 255));
        break;
      case 1:  // insert a random byte
        s.insert(s.begin() + at, static_cast<char>(rng.uniformInt(0, 255)));
        break;
      case 2:  // delete a range
        s.erase(static_cast<std::size_t>(at), static_cast<std::size_t>(rng.uniformInt(1, 16)));
        break;
      case 3: {  // duplicate a range
        const std::string piece =
            s.substr(static_cast<std::size_t>(at), static_cast<std::size_t>(rng.uniformInt(1, 64)));
        s.insert(static_cast<std::size_t>(rng.uniformInt(0, n)), piece);
        break;
      }
      case 4:  // splice in a JSON token
        s.insert(static_cast<std::size_t>(at),
                 kTokens[rng.uniformInt(0, static_cast<int>(std::size(kTokens)) - 1)]);
        break;
      default:  // truncate
        s.resize(static_cast<std::size_t>(at));
        break;
    }
  }
  return s;
}

/// Feeds one input to every parser and checks what they accept; returns how many accepted.
int parseAll(const std::string& input) {
  const std::vector<std::string> phrases = {"chair", "pillow"};
  const std::vector<core::BoxPx> boxes = {{0, 0, 3, 2}, {2, 1, 8, 6}};
  int accepted = 0;
  const auto det = parseDetectResponse(input, phrases, kWidth, kHeight);
  EXPECT_EQ(det.ok(), det.error.empty());
  if (det.ok()) {
    ++accepted;
    for (const auto& b : *det.value) {
      EXPECT_TRUE(b.phrase >= 0 && b.phrase < 2 && b.score >= 0.0 && b.score <= 1.0);
      EXPECT_TRUE(!b.box.empty() && b.box.x0 >= 0 && b.box.x1 <= kWidth && b.box.y1 <= kHeight);
    }
  }
  const auto seg = parseSegmentResponse(input, boxes);
  EXPECT_EQ(seg.ok(), seg.error.empty());
  if (seg.ok()) {
    ++accepted;
    EXPECT_EQ(seg.value->size(), boxes.size());
    for (std::size_t i = 0; i < seg.value->size() && i < boxes.size(); ++i)
      EXPECT_EQ((*seg.value)[i].data.size(), static_cast<std::size_t>(boxes[i].width()) *
                                                 static_cast<std::size_t>(boxes[i].height()));
  }
  const auto chat = parseChatResponse(input);
  EXPECT_EQ(chat.ok(), chat.error.empty());
  if (chat.ok()) {
    ++accepted;
    EXPECT_TRUE(chat.value->score >= 0.0 && chat.value->score <= 1.0) << chat.value->score;
  }
  const auto dreq = parseDetectRequest(input);
  const auto sreq = parseSegmentRequest(input);
  const auto creq = parseChatRequest(input);
  accepted += dreq.ok() + sreq.ok() + creq.ok();
  if (dreq.ok() && dreq.value->sim) {
    const core::ImageI32& ids = dreq.value->sim->object_id;
    EXPECT_EQ(ids.data.size(),
              static_cast<std::size_t>(ids.width) * static_cast<std::size_t>(ids.height));
  }
  return accepted;
}

TEST(ProtocolFuzz, MutatedMessagesNeverCrashAnyParser) {
  const std::uint64_t seed = test::testSeed();
  const char* env = std::getenv("SONAR_FUZZ_INPUTS");
  const long inputs = env ? std::atol(env) : 120000;
  core::Rng rng(seed);
  const auto corpus = seedCorpus();
  for (const auto& c : corpus) ASSERT_GE(parseAll(c), 1) << "every seed message parses: " << c;
  const auto t0 = std::chrono::steady_clock::now();
  long accepted = 0;
  for (long i = 0; i < inputs; ++i) {
    std::string input =
        corpus[static_cast<std::size_t>(rng.uniformInt(0, static_cast<int>(corpus.size()) - 1))];
    input = mutate(std::move(input), rng);
    accepted += parseAll(input) > 0;
    if (::testing::Test::HasFailure()) {
      ADD_FAILURE() << "seed " << seed << ", input " << i << ": " << input;
      return;
    }
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("fuzzed %ld inputs (seed %llu) in %.1f s; %ld accepted by some parser\n", inputs,
              static_cast<unsigned long long>(seed), s, accepted);
  EXPECT_GT(accepted, 0);  // the mutations must not all be trivially broken
}

}  // namespace
}  // namespace sonar::perception
