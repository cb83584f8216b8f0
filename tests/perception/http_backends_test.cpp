// The HTTP transport and clients against small in-test servers: retries, timeouts, the circuit
// breaker, and malformed replies (never an exception, always a status).

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <functional>
#include <thread>

#include <nlohmann/json.hpp>

#include "sonar/core/categories.hpp"
#include "sonar/perception/http_backends.hpp"
#include "sonar/perception/http_transport.hpp"
#include "sonar/perception/perception_protocol.hpp"
#include "test_util.hpp"

#include <httplib.h>  // last: it pulls in a macro that breaks Eigen's headers

namespace sonar::perception {
namespace {

using core::PerceptionStatus;
using Handler = std::function<void(const httplib::Request&, httplib::Response&)>;

/// A loopback server on a free port answering every POST with `handler`, counting requests.
class TestServer {
 public:
  explicit TestServer(Handler handler) {
    server_.Post(".*", [this, handler](const httplib::Request& req, httplib::Response& res) {
      ++requests;
      handler(req, res);
    });
    port_ = server_.bind_to_any_port("127.0.0.1");
    thread_ = std::thread([this] { server_.listen_after_bind(); });
    while (!server_.is_running()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  ~TestServer() {
    server_.stop();
    thread_.join();
  }
  std::string url() const { return "http://127.0.0.1:" + std::to_string(port_); }
  std::atomic<int> requests{0};

 private:
  httplib::Server server_;
  int port_ = 0;
  std::thread thread_;
};

ServiceConfig fast(const std::string& url) {
  ServiceConfig c;
  c.url = url;
  c.timeout_ms = 300;
  c.retries = 2;
  c.backoff_ms = 1;
  c.retry_after_s = 60.0;
  return c;
}

core::Observation smallFrame() {
  core::Observation obs;
  obs.rgb = core::ImageRgb8(32, 24, 3, 90);
  obs.step = 3;
  return obs;
}

TEST(ServiceUrl, AcceptsHttpHostPortPathAndRejectsTheRest) {
  const ServiceUrl u = parseServiceUrl("http://gpu-box.local:8080/sam/", "--perception");
  EXPECT_EQ(u.scheme_host_port, "http://gpu-box.local:8080");
  EXPECT_EQ(u.path_prefix, "/sam");
  EXPECT_EQ(parseServiceUrl("https://[::1]:9000", "x").scheme_host_port, "https://[::1]:9000");
  for (const char* bad : {"127.0.0.1:8080", "ftp://host:21", "http://", "http://host:0",
                          "http://host:70000", "http://ho st:80", "http://host:80?q=1"}) {
    EXPECT_EQ(test::errorOf([&] { parseServiceUrl(bad, "--perception"); }),
              std::string("--perception: expected http://HOST:PORT[/PATH], got '") + bad + "'");
  }
}

TEST(HttpTransport, RetriesAServerErrorThenSkipsTheServiceUntilReset) {
  TestServer server([](const httplib::Request&, httplib::Response& res) { res.status = 503; });
  HttpTransport t(fast(server.url()));
  const HttpReply r = t.post("/detect", "{}");
  EXPECT_EQ(r.status, PerceptionStatus::kUnavailable);
  EXPECT_EQ(server.requests.load(), 3);  // the first attempt and two retries
  // The breaker is open: no traffic, an immediate failure.
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(t.post("/detect", "{}").status, PerceptionStatus::kUnavailable);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::milliseconds(5));
  EXPECT_EQ(server.requests.load(), 3);
  t.resetBreaker();
  t.post("/detect", "{}");
  EXPECT_EQ(server.requests.load(), 6);
  EXPECT_EQ(t.failedCalls(), 2);
}

TEST(HttpTransport, AClientErrorIsABadResponseAndNotRetried) {
  TestServer server([](const httplib::Request&, httplib::Response& res) { res.status = 422; });
  HttpTransport t(fast(server.url()));
  EXPECT_EQ(t.post("/detect", "{}").status, PerceptionStatus::kBadResponse);
  EXPECT_EQ(server.requests.load(), 1);
  EXPECT_EQ(t.post("/detect", "{}").status, PerceptionStatus::kBadResponse);  // breaker closed
}

TEST(HttpTransport, ASlowServiceTimesOutWithinTheBound) {
  TestServer server([](const httplib::Request&, httplib::Response& res) {
    std::this_thread::sleep_for(std::chrono::milliseconds(600));
    res.set_content("{}", "application/json");
  });
  ServiceConfig c = fast(server.url());
  c.timeout_ms = 100;
  c.retries = 1;
  HttpTransport t(c);
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(t.post("/detect", "{}").status, PerceptionStatus::kTimeout);
  // (retries + 1) · timeout + backoff, with slack for a loaded machine.
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::milliseconds(500));
}

TEST(HttpTransport, ADeadServiceIsUnavailable) {
  int port = 0;
  {
    TestServer gone([](const httplib::Request&, httplib::Response&) {});
    port = std::stoi(gone.url().substr(gone.url().rfind(':') + 1));
  }  // closed: nothing listens on the port now
  HttpTransport t(fast("http://127.0.0.1:" + std::to_string(port)));
  const HttpReply r = t.post("/detect", "{}");
  EXPECT_EQ(r.status, PerceptionStatus::kUnavailable);
  EXPECT_NE(r.error.find("127.0.0.1"), std::string::npos) << r.error;
}

TEST(HttpClients, MalformedRepliesBecomeStatusesNotCrashes) {
  TestServer server([](const httplib::Request& req, httplib::Response& res) {
    res.set_content(req.path == "/detect" ? R"({"detections": [{"label": 3}]})" : "{\"choices\":",
                    "application/json");
  });
  HttpDetectorConfig dc;
  dc.service = fast(server.url());
  HttpDetector detector(dc);
  const DetectionResult d = detector.detect(smallFrame(), core::allLabelIds());
  EXPECT_EQ(d.status, PerceptionStatus::kBadResponse);
  EXPECT_TRUE(d.detections.empty());
  EXPECT_NE(d.error.find("/detect"), std::string::npos) << d.error;
  HttpVlmConfig vc;
  vc.service = fast(server.url());
  HttpVlm vlm(vc);
  const VlmResult v = vlm.score(smallFrame(), *core::labelId("sofa"));
  EXPECT_EQ(v.status, PerceptionStatus::kBadResponse);
  EXPECT_EQ(server.requests.load(), 2);  // bad replies are not retried
}

TEST(HttpClients, DetectorAsksByPhraseAndMapsBoxesAndMasksBack) {
  std::string caption;
  TestServer server([&](const httplib::Request& req, httplib::Response& res) {
    if (req.path == "/detect") {
      caption = nlohmann::json::parse(req.body)["caption"];
      res.set_content(R"({"detections": [{"label": "pillow", "score": 0.9, "box": [2, 3, 6, 5]}]})",
                      "application/json");
    } else {
      const auto seg = parseSegmentRequest(req.body);
      ASSERT_TRUE(seg.ok()) << seg.error;
      ASSERT_EQ(seg.value->boxes.size(), 1u);
      core::Image<std::uint8_t> mask(4, 2, 1, 0);
      mask.at(1, 2) = 1;
      res.set_content(segmentResponseJson({mask}), "application/json");
    }
  });
  HttpDetectorConfig dc;
  dc.service = fast(server.url());
  dc.frame.synonyms = defaultSynonyms();
  HttpDetector detector(dc);
  const int cushion = *core::labelId("cushion"), sofa = *core::labelId("sofa");
  const DetectionResult d = detector.detect(smallFrame(), {sofa, cushion});
  ASSERT_EQ(d.status, PerceptionStatus::kOk) << d.error;
  EXPECT_EQ(caption, "sofa . pillow .");
  ASSERT_EQ(d.detections.size(), 1u);
  EXPECT_EQ(d.detections[0].label, cushion);
  EXPECT_EQ(d.detections[0].confidence, 0.9);
  EXPECT_EQ(d.detections[0].maskArea(), 1);
  EXPECT_TRUE(d.detections[0].covers(4, 4));  // row 3 + 1, column 2 + 2
}

TEST(HttpClients, VlmScoreIsTheYesShareOfTheAnswer) {
  std::string prompt;
  TestServer server([&](const httplib::Request& req, httplib::Response& res) {
    prompt = parseChatRequest(req.body).value->prompt;
    res.set_content(chatResponseJson("m", 0.5), "application/json");
  });
  HttpVlmConfig vc;
  vc.service = fast(server.url());
  vc.frame.synonyms = defaultSynonyms();
  HttpVlm vlm(vc);
  const VlmResult v = vlm.score(smallFrame(), *core::labelId("tv_monitor"));
  ASSERT_EQ(v.status, PerceptionStatus::kOk) << v.error;
  EXPECT_EQ(v.score, 1.0 / (1.0 + std::exp(-0.5)));
  EXPECT_EQ(prompt, "Seems like there is a tv ahead. Is that true? Answer yes or no.");
}

}  // namespace
}  // namespace sonar::perception
