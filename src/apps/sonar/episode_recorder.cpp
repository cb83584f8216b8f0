#include "apps/sonar/episode_recorder.hpp"

#include <chrono>
#include <filesystem>
#include <optional>
#include <set>

#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>

#include "sonar/core/categories.hpp"
#include "sonar/core/error.hpp"
#include "sonar/eval/episode_session.hpp"
#include "sonar/policy/sonar_agent.hpp"
#include "sonar/sim/geodesic.hpp"
#include "sonar/sim/topdown.hpp"
#include "sonar/viz/step_panel.hpp"
#include "sonar/viz/video_writer.hpp"

namespace sonar::apps {

namespace fs = std::filesystem;

VideoMode videoModeFromName(const std::string& name, const std::string& flag) {
  if (name == "none") return VideoMode::kNone;
  if (name == "failures") return VideoMode::kFailures;
  if (name == "all") return VideoMode::kAll;
  throw core::InputError(flag, "", "expected none, failures or all, got '" + name + "'");
}

namespace {

using Clock = std::chrono::steady_clock;

std::string lockState(const policy::StepTrace& t) {
  if (!t.locked) return "none (exploring)";
  return t.lock_confirmed ? "locked, confirmed" : "locked, verifying";
}

class EpisodeRecorder : public eval::EpisodeObserver {
 public:
  EpisodeRecorder(const RecorderOptions& options, std::shared_ptr<RecorderStats> stats,
                  const eval::Episode& episode, std::shared_ptr<const sim::Scene> scene,
                  const sim::LayeredNav& nav)
      : options_(options),
        stats_(std::move(stats)),
        episode_(episode),
        scene_(std::move(scene)),
        nav_(nav) {
    const auto t0 = Clock::now();
    fs::create_directories(fs::path(options_.out_dir) / "videos");
    video_ = std::make_unique<viz::VideoWriter>(videoPath(), viz::kPanelWidth, viz::kPanelHeight,
                                                options_.fps);
    account(t0);
  }

  void onStep(const core::Observation& obs, const policy::Agent& agent, core::Action action,
              const sim::Simulator& simulator) override {
    const auto t0 = Clock::now();
    body_floors_.push_back(eval::floorAt(*scene_, simulator.height()));
    viz::PanelInput in;
    in.observation = &obs;
    in.target = episode_.object_category;
    in.step = obs.step;
    in.action = std::string(core::actionName(action));
    in.pose.position_m = obs.gps_m;
    in.pose.yaw_rad = obs.compass_rad;
    trajectory_m_.push_back(obs.gps_m);
    in.trajectory_m = trajectory_m_;
    const auto* sonar = dynamic_cast<const policy::SonarAgent*>(&agent);
    if (sonar) {
      const policy::StepTrace& t = sonar->lastStep();
      in.detections = &sonar->lastDetections().detections;
      in.builder = &sonar->mapBuilder();
      in.path_m = t.path_m;
      in.goal_m = t.goal_m;
      in.waypoint_m = t.waypoint_m;
      if (t.lock) in.lock_m = t.lock->centre_m;
      in.sci = t.map.sci;
      in.sci_class = mapping::sciClassName(t.map.sci_class);
      in.w_pred = t.weights.w_pred;
      in.w_vlm = t.weights.w_vlm;
      in.lock_state = lockState(t);
      // The agent's own belief (its floor index counts from the start's floor), and the maps
      // shown are that floor's.
      if (scene_->floors.size() > 1)
        in.floor = "agent's floor " + std::to_string(t.floor) + (t.on_stairs ? " (on stairs)" : "");
      const policy::FrontierChoice& c = sonar->lastChoice();
      in.predicted_m = c.predicted_m;
      const auto& g = sonar->mapBuilder().maps().geometry;
      for (const auto& s : c.scores) in.frontier_scores.push_back({g.position(s.cell), s.dar});
    }
    // Only the copy is taken here; the panel is drawn on the encoder's thread.
    auto capture = std::make_shared<const viz::PanelCapture>(viz::capturePanel(in));
    if (options_.key_panels && sonar) keepKeyPanels(sonar->lastStep(), *capture);
    video_->write([capture] { return viz::drawPanel(*capture); });
    ++stats_->frames;
    account(t0);
  }

  void onEnd(const eval::EpisodeResult& result,
             const std::vector<Eigen::Vector2d>& trail) override {
    const auto t0 = Clock::now();
    const bool keep = options_.mode == VideoMode::kAll || !result.scores.success;
    if (!keep) {
      video_->discard();
      accountEncoder();
      account(t0);
      return;
    }
    video_->close();
    accountEncoder();
    ++stats_->videos;
    fs::create_directories(fs::path(options_.out_dir) / "trajectories");
    const sim::TopdownConfig tc;
    cv::Mat img = sim::drawTopdown(*scene_, nav_.layers.front(), tc);
    sim::drawTrajectory(img, *scene_, tc, trail, result.scores.success);
    sim::writePng(
        img,
        (fs::path(options_.out_dir) / "trajectories" / (episode_.episode_id + ".png")).string());
    if (scene_->floors.size() > 1) writeFloorTrajectories(trail, result.scores.success);
    if (options_.key_panels) {
      fs::create_directories(fs::path(options_.out_dir) / "panels");
      for (const auto& [name, panel] : {std::pair<const char*, const cv::Mat*>{"low_sci", &low_},
                                        {"high_sci", &high_},
                                        {"lock", &lock_}}) {
        if (panel->empty()) continue;
        sim::writePng(*panel, (fs::path(options_.out_dir) / "panels" /
                               (episode_.episode_id + "_" + name + ".png"))
                                  .string());
      }
    }
    account(t0);
  }

 private:
  std::string videoPath() const {
    return (fs::path(options_.out_dir) / "videos" / (episode_.episode_id + ".mp4")).string();
  }
  void account(Clock::time_point t0) {
    stats_->microseconds +=
        std::chrono::duration_cast<std::chrono::microseconds>(Clock::now() - t0).count();
  }
  void accountEncoder() {
    stats_->encoder_microseconds += static_cast<long long>(video_->encoderSeconds() * 1e6);
  }
  void keepKeyPanels(const policy::StepTrace& t, const viz::PanelCapture& capture) {
    // The first sparse and the first dense frame while exploring (after the look-around, so
    // that the maps show something), and the first lock.
    const bool exploring = !t.locked && t.goal_m.has_value() && t.map.fov_pixels > 0;
    if (exploring && low_.empty() && t.map.sci_class == mapping::SciClass::kSparse)
      low_ = viz::drawPanel(capture);
    if (exploring && high_.empty() && t.map.sci_class == mapping::SciClass::kDense)
      high_ = viz::drawPanel(capture);
    if (lock_.empty() && t.locked) lock_ = viz::drawPanel(capture);
  }

  /// In a house of several floors, trajectories/<id>_floor<k>.png for each floor the body was
  /// on: that floor alone, with the parts of the path walked on it (a ring where each part
  /// begins).
  void writeFloorTrajectories(const std::vector<Eigen::Vector2d>& trail, bool success) const {
    // trail[i] is the position before step i (the last one after the last step, on the floor
    // of the last step).
    const auto floor_of = [&](std::size_t i) {
      return body_floors_.empty() ? 0 : body_floors_[std::min(i, body_floors_.size() - 1)];
    };
    std::set<int> floors;
    for (std::size_t i = 0; i < trail.size(); ++i) floors.insert(floor_of(i));
    for (const int k : floors) {
      sim::TopdownConfig tc;
      tc.floor = k;
      cv::Mat img = sim::drawTopdown(*scene_, nav_.layers.at(static_cast<std::size_t>(k)), tc);
      std::vector<Eigen::Vector2d> part;
      for (std::size_t i = 0; i <= trail.size(); ++i) {
        if (i < trail.size() && floor_of(i) == k) {
          part.push_back(trail[i]);
        } else if (!part.empty()) {
          sim::drawTrajectory(img, *scene_, tc, part, success);
          part.clear();
        }
      }
      sim::writePng(img, (fs::path(options_.out_dir) / "trajectories" /
                          (episode_.episode_id + "_floor" + std::to_string(k) + ".png"))
                             .string());
    }
  }

  RecorderOptions options_;
  std::shared_ptr<RecorderStats> stats_;
  eval::Episode episode_;
  std::shared_ptr<const sim::Scene> scene_;
  const sim::LayeredNav& nav_;
  std::vector<int> body_floors_;  // the body's floor at each step
  std::unique_ptr<viz::VideoWriter> video_;
  std::vector<Eigen::Vector2d> trajectory_m_;
  cv::Mat low_, high_, lock_;
};

}  // namespace

eval::ObserverFactory makeRecorder(const RecorderOptions& options,
                                   std::shared_ptr<RecorderStats> stats) {
  if (options.mode == VideoMode::kNone) return {};
  // OpenCV's own worker threads would compete with the renderer's and the encoder's for the
  // same cores; the panels' image operations are small enough to run on the calling thread.
  cv::setNumThreads(1);
  return
      [options, stats](const eval::Episode& episode, const std::shared_ptr<const sim::Scene>& scene,
                       const sim::LayeredNav& nav) -> std::unique_ptr<eval::EpisodeObserver> {
        return std::make_unique<EpisodeRecorder>(options, stats, episode, scene, nav);
      };
}

}  // namespace sonar::apps
