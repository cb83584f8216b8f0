// `sonar serve-perception`: the SIMULATED detector and VLM behind the HTTP protocols of the real
// services (docs/perception-protocol.md), so the HTTP clients are tested end to end and
// perception can run in another process or on another machine.

#include <malloc.h>

#include <iostream>
#include <memory>

#include "apps/sonar/commands.hpp"
#include "sonar/core/error.hpp"
#include "sonar/perception/perception_protocol.hpp"
#include "sonar/perception/simulated_detector.hpp"
#include "sonar/perception/simulated_vlm.hpp"

// Last: a system header it pulls in defines a macro `res` that breaks Eigen's headers.
#include <httplib.h>

namespace sonar::apps {

perception::RelatednessTable defaultRelatedness();  // perceive_commands.cpp

namespace {

using perception::SimulationFields;

/// A handler's answer: HTTP status and JSON body.
struct Reply {
  int status = 200;
  std::string body;
};

Reply error(int status, const std::string& message) {
  return {status, nlohmann::json({{"error", message}}).dump()};
}

const char kNeedsSimulation[] =
    "this is sonar serve-perception: the SIMULATED backends need the simulation-only fields "
    "(docs/perception-protocol.md)";

/// The observation the simulated backends read, rebuilt from the simulation fields.
/// Moves the images (a frame is a few MB, handled on every request).
core::Observation frameOf(SimulationFields&& sim) {
  core::Observation obs;
  obs.step = sim.step;
  obs.depth = std::move(sim.depth);
  obs.ground_truth.object_id = std::move(sim.object_id);
  obs.ground_truth.object_label = std::move(sim.object_label);
  obs.ground_truth.room_type = std::move(sim.room_type);
  return obs;
}

/// The simulated detections of a request's frame; the detector is stateless given the seed, so
/// /detect and /segment recompute the same list.
perception::DetectionResult simulatedDetections(const perception::SimulatedDetectorConfig& preset,
                                                SimulationFields&& sim) {
  perception::SimulatedDetector detector(preset);
  detector.reset(sim.seed);
  const std::vector<int> prompts = sim.prompt_labels;
  return detector.detect(frameOf(std::move(sim)), prompts);
}

bool hasDetectorFields(const std::optional<SimulationFields>& sim) {
  return sim && !sim->object_id.empty() && !sim->object_label.empty();
}

Reply detect(const std::string& body, const perception::SimulatedDetectorConfig& preset) {
  auto req = perception::parseDetectRequest(body);
  if (!req.ok()) return error(400, req.error);
  if (!hasDetectorFields(req.value->sim)) return error(422, kNeedsSimulation);
  const std::vector<int> prompts = req.value->sim->prompt_labels;
  if (prompts.size() != req.value->phrases.size())
    return error(400, "sim.prompt_labels: expected one label id per category");
  std::vector<perception::BoxDetection> boxes;
  for (const core::Detection& d :
       simulatedDetections(preset, std::move(*req.value->sim)).detections) {
    const auto at = std::find(prompts.begin(), prompts.end(), d.label);
    boxes.push_back({static_cast<int>(at - prompts.begin()), d.confidence, d.box});
  }
  return {200, perception::detectResponseJson(boxes, req.value->phrases)};
}

bool sameBox(const core::BoxPx& a, const core::BoxPx& b) {
  return a.x0 == b.x0 && a.y0 == b.y0 && a.x1 == b.x1 && a.y1 == b.y1;
}

Reply segment(const std::string& body, const perception::SimulatedDetectorConfig& preset) {
  auto req = perception::parseSegmentRequest(body);
  if (!req.ok()) return error(400, req.error);
  if (!hasDetectorFields(req.value->sim)) return error(422, kNeedsSimulation);
  auto detections = simulatedDetections(preset, std::move(*req.value->sim)).detections;
  std::vector<bool> used(detections.size(), false);
  std::vector<core::Image<std::uint8_t>> masks;
  for (const core::BoxPx& box : req.value->boxes) {
    // The mask of the first unused detection with this box; a box the detector did not give
    // (a client's own box) gets the whole box.
    core::Image<std::uint8_t> mask(box.width(), box.height(), 1, 1);
    for (std::size_t i = 0; i < detections.size(); ++i) {
      if (used[i] || !sameBox(detections[i].box, box)) continue;
      used[i] = true;
      mask = std::move(detections[i].mask);
      break;
    }
    masks.push_back(std::move(mask));
  }
  return {200, perception::segmentResponseJson(masks)};
}

Reply chat(const std::string& body, const perception::RelatednessTable& table,
           const perception::SimulatedVlmConfig& config) {
  auto req = perception::parseChatRequest(body);
  if (!req.ok()) return error(400, req.error);
  auto& sim = req.value->sim;
  if (!sim || sim->object_label.empty() || sim->room_type.empty() || sim->target_label < 0)
    return error(422, kNeedsSimulation);
  perception::SimulatedVlm vlm(table, config);
  vlm.reset(sim->seed);
  const int target = sim->target_label;
  const core::Observation obs = frameOf(std::move(*sim));
  const perception::VlmResult r = vlm.score(obs, target);
  if (r.status != core::PerceptionStatus::kOk) return error(422, r.error);
  return {200, perception::chatResponseJson(req.value->model, vlm.noisyLogit(obs, target))};
}

void route(httplib::Server& server, const char* path, std::function<Reply(const std::string&)> f) {
  server.Post(path, [f](const httplib::Request& req, httplib::Response& res) {
    const Reply reply = f(req.body);
    res.status = reply.status;
    res.set_content(reply.body, "application/json");
  });
}

struct ServeOptions {
  std::string host = "127.0.0.1", detector = "default";
  int port = 8090;
};

int serve(const ServeOptions& o) {
  if (o.port < 0 || o.port > 65535)
    throw core::InputError("--port", "", "expected 0..65535, got " + std::to_string(o.port));
  // Each request allocates a few MB of frame buffers on one of the server's threads: keep that
  // memory in the heap instead of mapping and unmapping it every time (page faults dominated).
  mallopt(M_MMAP_THRESHOLD, 64 << 20);
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
  const perception::SimulatedDetectorConfig preset =
      perception::detectorPreset(o.detector, "--detector");
  const auto table = std::make_shared<perception::RelatednessTable>(defaultRelatedness());
  httplib::Server server;
  server.set_payload_max_length(std::size_t{64} << 20);
  server.set_tcp_nodelay(true);
  // One thread per kept-alive client connection: room for many evaluation workers (each agent
  // holds one connection per service).
  server.new_task_queue = [] { return new httplib::ThreadPool(32); };
  route(server, "/detect", [preset](const std::string& b) { return detect(b, preset); });
  route(server, "/segment", [preset](const std::string& b) { return segment(b, preset); });
  const perception::SimulatedVlmConfig vlm = perception::vlmFor(preset);
  route(server, "/v1/chat/completions",
        [table, vlm](const std::string& b) { return chat(b, *table, vlm); });
  server.Get("/health", [](const httplib::Request&, httplib::Response& res) {
    res.set_content(R"({"status":"ok"})", "application/json");
  });
  const int port = o.port == 0 ? server.bind_to_any_port(o.host)
                               : (server.bind_to_port(o.host, o.port) ? o.port : -1);
  if (port <= 0) {
    throw core::InputError("--port", "",
                           "cannot listen on " + o.host + ":" + std::to_string(o.port));
  }
  // Tests and scripts read the bound port from this line (with --port 0 the system picks it).
  std::cout << "sonar serve-perception: listening on http://" << o.host << ":" << port
            << " (simulated detector '" << o.detector << "', simulated VLM)" << std::endl;
  return server.listen_after_bind() ? 0 : 1;
}

}  // namespace

void addPerceptionServer(CLI::App& app, Action& action) {
  auto o = std::make_shared<ServeOptions>();
  CLI::App* sp = app.add_subcommand(
      "serve-perception",
      "Serve the simulated detector and VLM over HTTP (docs/perception-protocol.md)");
  sp->add_option("--port", o->port, "TCP port; 0 picks a free one (printed on stdout)");
  sp->add_option("--host", o->host, "Address to listen on (default 127.0.0.1: loopback only)");
  sp->add_option("--detector", o->detector,
                 "Simulated detector preset: default, clean or realistic");
  sp->callback([o, &action] { action = [o] { return serve(*o); }; });
}

}  // namespace sonar::apps
