// The perception services' JSON messages (docs/perception-protocol.md): builders and parsers.

#include <gtest/gtest.h>

#include <cmath>

#include <nlohmann/json.hpp>

#include "sonar/core/categories.hpp"
#include "sonar/core/rng.hpp"
#include "sonar/perception/base64.hpp"
#include "sonar/perception/http_backends.hpp"
#include "sonar/perception/perception_protocol.hpp"
#include "test_util.hpp"

namespace sonar::perception {
namespace {

using nlohmann::json;

core::Image<std::uint8_t> randomMask(core::Rng& rng, int w, int h) {
  core::Image<std::uint8_t> m(w, h, 1, 0);
  for (auto& v : m.data) v = rng.uniform01() < 0.4 ? 1 : 0;
  return m;
}

TEST(Base64, RoundTripsAnyBytesAndRejectsBadText) {
  const std::uint64_t seed = test::testSeed();
  core::Rng rng(seed);
  for (int n = 0; n < 200; ++n) {
    std::string bytes(static_cast<std::size_t>(n), '\0');
    for (auto& b : bytes) b = static_cast<char>(rng.uniformInt(0, 255));
    const auto back = base64Decode(base64Encode(bytes));
    ASSERT_TRUE(back.has_value()) << "seed " << seed << " n " << n;
    EXPECT_EQ(*back, bytes) << "seed " << seed << " n " << n;
  }
  EXPECT_EQ(base64Encode("Man"), "TWFu");
  EXPECT_EQ(base64Encode("Ma"), "TWE=");
  for (const char* bad : {"TWE", "TW=u", "T===", "TWF!", "=TWF"})
    EXPECT_FALSE(base64Decode(bad).has_value()) << bad;
}

TEST(MaskRle, RoundTripsAndRejectsRunsNotCoveringTheBox) {
  core::Rng rng(test::testSeed());
  for (int k = 0; k < 50; ++k) {
    const int w = rng.uniformInt(1, 40), h = rng.uniformInt(1, 40);
    const auto mask = randomMask(rng, w, h);
    const auto runs = maskToRle(mask);
    const auto back = maskFromRle(std::vector<long long>(runs.begin(), runs.end()), w, h);
    ASSERT_TRUE(back.has_value());
    EXPECT_EQ(back->data, mask.data);
  }
  EXPECT_EQ(maskToRle(core::Image<std::uint8_t>(3, 1, 1, 1)), (std::vector<int>{0, 3}));
  EXPECT_FALSE(maskFromRle({1, 2}, 2, 2).has_value());   // 3 of 4 pixels
  EXPECT_FALSE(maskFromRle({5}, 2, 2).has_value());      // too many
  EXPECT_FALSE(maskFromRle({-1, 5}, 2, 2).has_value());  // negative run
}

TEST(ChatProtocol, SimulatedLogitsSurviveTheTripBitForBit) {
  const std::uint64_t seed = test::testSeed();
  core::Rng rng(seed);
  for (int k = 0; k < 20000; ++k) {
    const double logit = rng.normal(0.0, 4.0);
    const auto parsed = parseChatResponse(chatResponseJson("m", logit));
    ASSERT_TRUE(parsed.ok()) << parsed.error;
    EXPECT_TRUE(parsed.value->from_logprobs);
    // Exactly the simulated VLM's sigmoid, not approximately.
    ASSERT_EQ(parsed.value->score, 1.0 / (1.0 + std::exp(-logit))) << "seed " << seed;
  }
}

json chatWith(const json& top_logprobs, const std::string& answer) {
  json choice = {{"message", {{"role", "assistant"}, {"content", answer}}}};
  if (!top_logprobs.is_null()) {
    choice["logprobs"] = {
        {"content",
         json::array({{{"token", answer}, {"logprob", -0.1}, {"top_logprobs", top_logprobs}}})}};
  }
  return {{"choices", json::array({choice})}};
}

TEST(ChatProtocol, ScoreIsTheShareOfYesOverYesAndNo) {
  const json top = json::array({{{"token", " Yes"}, {"logprob", std::log(0.6)}},
                                {{"token", "No"}, {"logprob", std::log(0.2)}},
                                {{"token", "yes."}, {"logprob", std::log(0.1)}},
                                {{"token", "Maybe"}, {"logprob", std::log(0.05)}}});
  const auto s = parseChatResponse(chatWith(top, "Yes").dump());
  ASSERT_TRUE(s.ok()) << s.error;
  EXPECT_NEAR(s.value->score, 0.7 / 0.9, 1e-12);
  EXPECT_TRUE(s.value->from_logprobs);
  // Only one answer among the alternatives: certain.
  const json only_no =
      json::array({{{"token", "no"}, {"logprob", -0.01}}, {{"token", "The"}, {"logprob", -5.0}}});
  EXPECT_EQ(parseChatResponse(chatWith(only_no, "no").dump()).value->score, 0.0);
}

TEST(ChatProtocol, FallsBackToTheAnswerTextWithoutLogprobs) {
  const auto yes = parseChatResponse(chatWith(nullptr, "Yes.").dump());
  ASSERT_TRUE(yes.ok()) << yes.error;
  EXPECT_EQ(yes.value->score, 1.0);
  EXPECT_FALSE(yes.value->from_logprobs);
  EXPECT_EQ(parseChatResponse(chatWith(nullptr, " no, there is not").dump()).value->score, 0.0);
  // Logprobs that name neither answer: the text decides.
  const json neither = json::array({{{"token", "Sure"}, {"logprob", -0.2}}});
  EXPECT_EQ(parseChatResponse(chatWith(neither, "yes").dump()).value->score, 1.0);
  EXPECT_FALSE(parseChatResponse(chatWith(nullptr, "Maybe").dump()).ok());
  EXPECT_FALSE(parseChatResponse(chatWith(nullptr, "Yesterday").dump()).ok());
}

TEST(ChatProtocol, MalformedResponsesAreRejected) {
  for (const std::string bad :
       {"", "not json", "{}", R"({"choices": []})", R"({"choices": [{}]})",
        R"({"choices": [{"message": {"content": 3}}]})",
        R"({"choices": [{"logprobs": {"content": [{"token": "Yes", "logprob": 0.5}]}}]})",
        R"({"choices": [{"logprobs": {"content": [{"token": 7, "logprob": -1}]}}]})",
        R"({"choices": "Yes"})", "[1, 2, 3]"}) {
    const auto r = parseChatResponse(bad);
    EXPECT_FALSE(r.ok()) << bad;
    EXPECT_FALSE(r.error.empty()) << bad;
  }
}

TEST(ChatProtocol, RequestIsOpenAiChatWithOneYesNoToken) {
  ChatRequest req;
  req.model = "SmolVLM-500M-Instruct";
  req.prompt = "Seems like there is a sofa ahead. Is that true? Answer yes or no.";
  req.image_jpeg = std::string("\xff\xd8\xff\xe0 jpeg", 9);
  req.top_logprobs = 5;
  const json j = json::parse(chatRequestJson(req));
  EXPECT_EQ(j["max_tokens"], 1);
  EXPECT_EQ(j["logprobs"], true);
  EXPECT_EQ(j["top_logprobs"], 5);
  EXPECT_FALSE(j.contains("sonar_sim"));
  const json& content = j["messages"][0]["content"];
  EXPECT_EQ(content[0]["image_url"]["url"],
            "data:image/jpeg;base64," + base64Encode(req.image_jpeg));
  EXPECT_EQ(content[1]["text"], req.prompt);
  const auto back = parseChatRequest(j.dump());
  ASSERT_TRUE(back.ok()) << back.error;
  EXPECT_EQ(back.value->image_jpeg, req.image_jpeg);
  EXPECT_EQ(back.value->prompt, req.prompt);
  EXPECT_FALSE(back.value->sim.has_value());
}

SimulationFields someFrame(core::Rng& rng, int w, int h) {
  SimulationFields s;
  s.seed = 0xfedcba9876543210ull;  // above 2^63: must survive JSON
  s.step = 417;
  s.object_id = core::ImageI32(w, h, 1, -1);
  s.object_label = core::ImageI32(w, h, 1, -1);
  s.depth = core::ImageF32(w, h, 1, 0.0f);
  for (std::size_t i = 0; i < s.object_id.data.size(); ++i) {
    s.object_id.data[i] = rng.uniformInt(-1, 9);
    s.object_label.data[i] = rng.uniformInt(-1, 30);
    s.depth.data[i] = static_cast<float>(rng.uniform01() * 5.0);
  }
  s.prompt_labels = {3, 1, 4};
  return s;
}

TEST(DetectProtocol, SimulationFieldsRoundTripExactly) {
  core::Rng rng(test::testSeed());
  DetectRequest req;
  req.image_jpeg = "jpeg bytes";
  req.width = 16;
  req.height = 12;
  req.phrases = {"chair", "pillow", "tv"};
  const SimulationFields sim = someFrame(rng, req.width, req.height);
  req.sim_json = simulationJson(sim);
  const std::string body = detectRequestJson(req);
  EXPECT_EQ(json::parse(body)["caption"], "chair . pillow . tv .");
  const auto back = parseDetectRequest(body);
  ASSERT_TRUE(back.ok()) << back.error;
  ASSERT_TRUE(back.value->sim.has_value());
  const SimulationFields& s = *back.value->sim;
  EXPECT_EQ(s.seed, sim.seed);
  EXPECT_EQ(s.step, sim.step);
  EXPECT_EQ(s.object_id.data, sim.object_id.data);
  EXPECT_EQ(s.object_label.data, sim.object_label.data);
  EXPECT_EQ(s.depth.data, sim.depth.data);  // bit for bit
  EXPECT_TRUE(s.room_type.empty());
  EXPECT_EQ(s.prompt_labels, sim.prompt_labels);
  EXPECT_EQ(back.value->phrases, req.phrases);
}

TEST(DetectProtocol, ResponsesRoundAndClipBoxesAndRejectNonsense) {
  const std::vector<std::string> phrases = {"chair", "pillow"};
  const auto good = parseDetectResponse(
      R"({"detections": [{"label": "pillow", "score": 0.8, "box": [-3.2, 10.4, 20.6, 500]},
                         {"label": "chair", "score": 0.4, "box": [700, 0, 800, 10]}]})",
      phrases, 640, 480);
  ASSERT_TRUE(good.ok()) << good.error;
  ASSERT_EQ(good.value->size(), 1u);  // the second box lies outside the image
  const BoxDetection& b = good.value->front();
  EXPECT_EQ(b.phrase, 1);
  EXPECT_EQ(b.score, 0.8);
  EXPECT_EQ(b.box.x0, 0);
  EXPECT_EQ(b.box.y0, 10);
  EXPECT_EQ(b.box.x1, 21);
  EXPECT_EQ(b.box.y1, 480);
  for (const std::string bad :
       {R"({"detections": [{"label": "sofa", "score": 0.8, "box": [0, 0, 5, 5]}]})",
        R"({"detections": [{"label": "chair", "score": 1.5, "box": [0, 0, 5, 5]}]})",
        R"({"detections": [{"label": "chair", "score": 0.5, "box": [0, 0, 5]}]})",
        R"({"detections": [{"label": "chair", "score": 0.5, "box": [0, 0, "5", 5]}]})",
        R"({"detections": [{"label": "chair", "score": 0.5, "box": [0, 0, 1e300, 5]}]})",
        R"({"detections": {"label": "chair"}})", R"({"boxes": []})", "{", ""}) {
    EXPECT_FALSE(parseDetectResponse(bad, phrases, 640, 480).ok()) << bad;
  }
}

TEST(SegmentProtocol, MasksMatchTheirBoxesOrTheReplyIsRejected) {
  core::Rng rng(test::testSeed());
  const std::vector<core::BoxPx> boxes = {{0, 0, 4, 3}, {10, 10, 12, 15}};
  const std::vector<core::Image<std::uint8_t>> masks = {randomMask(rng, 4, 3),
                                                        randomMask(rng, 2, 5)};
  const auto back = parseSegmentResponse(segmentResponseJson(masks), boxes);
  ASSERT_TRUE(back.ok()) << back.error;
  EXPECT_EQ((*back.value)[0].data, masks[0].data);
  EXPECT_EQ((*back.value)[1].data, masks[1].data);
  EXPECT_FALSE(parseSegmentResponse(segmentResponseJson({masks[0]}), boxes).ok());  // one short
  EXPECT_FALSE(parseSegmentResponse(segmentResponseJson({masks[1], masks[0]}), boxes).ok());
  EXPECT_FALSE(parseSegmentResponse(R"({"masks": [{"rle": [1, -1]}, {"rle": [10]}]})", boxes).ok());
  EXPECT_FALSE(parseSegmentResponse(R"({"masks": [{"rle": [12.5]}, {"rle": [10]}]})", boxes).ok());
}

TEST(Synonyms, AskCategoriesByTheirCommonNamesAndRejectAmbiguity) {
  const auto synonyms = defaultSynonyms();
  EXPECT_EQ(categoryPhrase(*core::labelId("cushion"), synonyms), "pillow");
  EXPECT_EQ(categoryPhrase(*core::labelId("chest_of_drawers"), {}), "chest of drawers");
  EXPECT_EQ(categoryPhrase(*core::labelId("sofa"), synonyms), "sofa");
  EXPECT_NO_THROW(checkSynonyms(synonyms, "f.yaml: synonyms"));
  EXPECT_EQ(test::errorOf([] {
              checkSynonyms({{"sofaa", "couch"}}, "f.yaml: synonyms");
            }),
            "f.yaml: synonyms: sofaa: unknown category");
  EXPECT_EQ(test::errorOf([] {
              checkSynonyms({{"stool", "chair"}}, "f.yaml: synonyms");
            }),
            "f.yaml: synonyms: stool: 'chair' would ask for two categories");
}

}  // namespace
}  // namespace sonar::perception
