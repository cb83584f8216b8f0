#include <algorithm>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <memory>
#include <thread>

#include "apps/sonar/benches.hpp"
#include "apps/sonar/commands.hpp"
#include "sonar/core/error.hpp"
#include "sonar/core/geometry.hpp"
#include "sonar/core/rng.hpp"
#include "sonar/core/statistics.hpp"
#include "sonar/sim/agent_body.hpp"
#include "sonar/sim/frame_io.hpp"
#include "sonar/sim/house_generator.hpp"
#include "sonar/sim/house_priors.hpp"
#include "sonar/sim/navigability.hpp"
#include "sonar/sim/renderer.hpp"
#include "sonar/sim/scene_io.hpp"

namespace sonar::apps {

namespace fs = std::filesystem;

namespace {

double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

/// Poses of a seeded random walk of the agent's body (forward 70 %, turns 30 %).
std::vector<core::Pose2> randomWalk(const sim::Scene& scene, int frames, std::uint64_t seed) {
  const sim::NavGrid grid = sim::buildNavGrid(scene, {});
  const sim::CollisionWorld world(scene, {});
  const std::vector<core::CellIndex> cells = sim::mainComponentCells(grid);
  core::Rng rng(seed);
  sim::AgentBody body(world, {});
  core::Pose2 start;
  start.position_m =
      grid.geometry.position(cells[rng.uniformInt(0, static_cast<int>(cells.size()) - 1)]);
  start.yaw_rad = rng.uniform(-M_PI, M_PI);
  body.reset(start);
  std::vector<core::Pose2> poses;
  for (int i = 0; i < frames; ++i) {
    poses.push_back(body.pose());
    const double u = rng.uniform01();
    body.apply(u < 0.7 ? sim::Action::kMoveForward
                       : (u < 0.85 ? sim::Action::kTurnLeft : sim::Action::kTurnRight));
  }
  return poses;
}

}  // namespace

void addRenderCommands(CLI::App& app, Action& action) {
  struct RenderOptions {
    std::string scene, out;
    double x = 0, y = 0, yaw_deg = 0;
    int threads = 2, floor = 0;
  };
  auto ro = std::make_shared<RenderOptions>();
  CLI::App* render =
      app.add_subcommand("render", "Render RGB, depth and semantic images at a pose");
  render->add_option("--scene", ro->scene, "Scene JSON")->required();
  render->add_option("--x", ro->x, "Camera x [m], world frame")->required();
  render->add_option("--y", ro->y, "Camera y [m], world frame")->required();
  render->add_option("--yaw", ro->yaw_deg, "Heading [deg], CCW from +x")->required();
  render->add_option("--floor", ro->floor, "Floor the camera stands on (default 0)");
  render->add_option("--threads", ro->threads, "Render threads (default 2)");
  render->add_option("--out", ro->out, "Output folder")->required();
  render->callback([ro, &action] {
    action = [ro] {
      if (ro->threads < 1) throw core::InputError("--threads", "", "expected a positive integer");
      const sim::Scene scene = sim::loadScene(ro->scene);
      if (ro->floor < 0 || ro->floor >= scene.floorCount())
        throw core::InputError(
            "--floor", "",
            "expected a floor of the scene, 0 to " + std::to_string(scene.floorCount() - 1));
      fs::create_directories(ro->out);
      sim::RendererConfig config;
      const sim::Renderer renderer(scene, config);
      core::Pose2 pose;
      pose.position_m = {ro->x, ro->y};
      pose.yaw_rad = core::degToRad(ro->yaw_deg);
      sim::RenderedFrame frame;
      const double floor_z = scene.elevation(ro->floor);
      renderer.render(pose, frame, ro->threads, floor_z);  // warm-up: first touch of the buffers
      const auto t0 = std::chrono::steady_clock::now();
      renderer.render(pose, frame, ro->threads, floor_z);
      const double ms = msSince(t0);
      sim::writeFramePngs(frame.rgb, frame.depth, frame.ground_truth, scene, ro->out);
      std::cout << "frame " << config.camera.width_px << "x" << config.camera.height_px << " in "
                << ms << " ms (" << ro->threads << " threads); wrote " << ro->out
                << "/{rgb,depth,semantic}.png\n";
      return 0;
    };
  });

  CLI::App* bench = app.add_subcommand("bench", "Timings (JSON with medians and p90 in ms)");
  bench->require_subcommand(1);
  struct BenchOptions {
    RenderBenchOptions bench;
    std::string out;
  };
  auto bo = std::make_shared<BenchOptions>();
  CLI::App* brender = bench->add_subcommand(
      "render",
      "Frames per second at 640x480 along seeded random walks, 1 and 2 threads, and Embree's "
      "traversal alone of the same rays");
  brender->add_option("--frames", bo->bench.frames, "Frames per house (default 200)");
  brender->add_option("--houses", bo->bench.houses, "Houses, seeds 1..N (default 3)");
  brender->add_option("--profile", bo->bench.profile, "House generator profile: default or mp3d");
  brender->add_option("--out", bo->out, "Also write the JSON here");
  brender->callback([bo, &action] {
    action = [bo] {
      emitJson(renderBench(bo->bench), bo->out);
      return 0;
    };
  });
}

nlohmann::json renderBench(const RenderBenchOptions& o) {
  if (o.frames < 1 || o.houses < 1) {
    throw core::InputError("--frames/--houses", "", "expected positive integers");
  }
  const sim::HousePriors& priors = sim::housePriorsForProfile(o.profile);
  sim::RendererConfig config;
  std::vector<double> ms1, ms2, bare_ms, bare1_ms;
  std::size_t triangles = 0;
  for (int h = 1; h <= o.houses; ++h) {
    const sim::Scene scene = sim::generateHouse(static_cast<std::uint64_t>(h),
                                                sim::houseConfigForPriors(priors), priors);
    const sim::Renderer renderer(scene, config);
    triangles += renderer.triangleCount();
    const auto poses = randomWalk(scene, o.frames, 1000 + h);
    sim::RenderedFrame frame;
    renderer.render(poses.front(), frame, 1);
    for (int threads : {1, 2}) {
      for (const auto& pose : poses) {
        const auto t0 = std::chrono::steady_clock::now();
        renderer.render(pose, frame, threads);
        (threads == 1 ? ms1 : ms2).push_back(msSince(t0));
      }
    }
    for (const auto& pose : poses) {
      bare1_ms.push_back(1e3 * renderer.traversalSeconds(pose, 1));
      bare_ms.push_back(1e3 * renderer.traversalSeconds(pose, 2));
    }
  }
  const double rays = static_cast<double>(config.camera.width_px) * config.camera.height_px;
  nlohmann::json j;
  j["width"] = config.camera.width_px;
  j["height"] = config.camera.height_px;
  j["frames"] = ms1.size();
  j["houses"] = o.houses;
  j["profile"] = o.profile;
  j["triangles_mean"] = triangles / o.houses;
  j["render_ms_median_1_thread"] = core::quantile(ms1, 0.5);
  j["render_ms_p90_1_thread"] = core::quantile(ms1, 0.9);
  j["render_ms_median_2_threads"] = core::quantile(ms2, 0.5);
  j["render_ms_p90_2_threads"] = core::quantile(ms2, 0.9);
  j["fps_1_thread"] = 1000.0 / core::quantile(ms1, 0.5);
  j["fps_2_threads"] = 1000.0 / core::quantile(ms2, 0.5);
  // The reference: Embree alone on the same rays, packets and 2 threads (Renderer docs).
  j["bare_embree_ms_median_2_threads"] = core::quantile(bare_ms, 0.5);
  j["bare_embree_mrays_per_s"] = rays / core::quantile(bare_ms, 0.5) / 1e3;
  j["render_mrays_per_s_2_threads"] = rays / core::quantile(ms2, 0.5) / 1e3;
  j["efficiency"] = core::quantile(bare_ms, 0.5) / core::quantile(ms2, 0.5);
  j["bare_embree_ms_median_1_thread"] = core::quantile(bare1_ms, 0.5);
  j["efficiency_1_thread"] = core::quantile(bare1_ms, 0.5) / core::quantile(ms1, 0.5);
  j["hardware_threads"] = std::thread::hardware_concurrency();
  return j;
}

}  // namespace sonar::apps
