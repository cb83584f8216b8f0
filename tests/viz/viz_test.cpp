#include <filesystem>
#include <memory>
#include <stdexcept>

#include <gtest/gtest.h>
#include <opencv2/videoio.hpp>

#include "sonar/core/error.hpp"
#include "sonar/viz/step_panel.hpp"
#include "sonar/viz/video_writer.hpp"

namespace sonar::viz {
namespace {

namespace fs = std::filesystem;

TEST(StepPanel, HasTheFixedSizeAndShowsTheFrame) {
  core::Observation obs;
  obs.rgb = core::ImageRgb8(640, 480, 3, 0);
  for (int r = 0; r < 480; ++r)
    for (int c = 0; c < 640; ++c) obs.rgb.at(r, c, 0) = 255;  // pure red frame
  obs.depth = core::ImageF32(640, 480, 1, 2.0f);
  mapping::FusionMapBuilder builder;
  builder.reset(10);
  builder.update(obs, {}, 0.5);
  PanelInput in;
  in.observation = &obs;
  in.builder = &builder;
  in.target = "toilet";
  in.predicted_m = {Eigen::Vector2d(1.0, 1.0)};
  in.frontier_scores = {{Eigen::Vector2d(1.5, 0.0), 0.2}, {Eigen::Vector2d(1.5, 0.5), 0.9}};
  const cv::Mat panel = drawStepPanel(in);
  ASSERT_EQ(panel.cols, kPanelWidth);
  ASSERT_EQ(panel.rows, kPanelHeight);
  EXPECT_EQ(kPanelWidth % 2, 0);
  EXPECT_EQ(kPanelHeight % 2, 0);
  // The RGB tile (top left) is the red frame in BGR, away from its label.
  const cv::Vec3b px = panel.at<cv::Vec3b>(200, 200);
  EXPECT_EQ(px, cv::Vec3b(0, 0, 255));
  // The map tiles are drawn (not the blank background).
  const cv::Vec3b tile = panel.at<cv::Vec3b>(kPanelHeight - 5, 5);
  EXPECT_NE(tile, cv::Vec3b(24, 24, 24));
}

TEST(StepPanel, ACaptureDrawsTheSamePanelAfterItsSourcesAreGone) {
  cv::Mat direct, later;
  {
    core::Observation obs;
    obs.rgb = core::ImageRgb8(640, 480, 3, 90);
    obs.depth = core::ImageF32(640, 480, 1, 1.5f);
    core::Detection det;
    det.label = 0;
    det.confidence = 0.8;
    det.box = {100, 100, 300, 260};
    det.mask = core::Image<std::uint8_t>(200, 160, 1, 1);
    std::vector<core::Detection> dets = {det};
    auto builder = std::make_unique<mapping::FusionMapBuilder>();
    builder->reset(0);
    builder->update(obs, dets, 0.7);
    PanelInput in;
    in.observation = &obs;
    in.detections = &dets;
    in.builder = builder.get();
    in.target = "bed";
    in.trajectory_m = {Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(0.5, 0.0)};
    in.predicted_m = {Eigen::Vector2d(1.0, -1.0)};
    direct = drawStepPanel(in);
    const PanelCapture capture = capturePanel(in);
    // The map changes after the capture: the captured panel must not.
    obs.depth = core::ImageF32(640, 480, 1, 0.6f);
    builder->update(obs, {}, 0.1);
    builder.reset();
    obs = core::Observation();
    dets.clear();
    later = drawPanel(capture);
  }
  ASSERT_EQ(direct.size(), later.size());
  EXPECT_EQ(cv::norm(direct, later, cv::NORM_INF), 0.0);
}

TEST(VideoWriter, DrawsDeferredFramesInOrderAndReportsTheirFailure) {
  const fs::path dir = fs::path(::testing::TempDir()) / "viz_video_deferred";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string path = (dir / "clip.mp4").string();
  {
    VideoWriter w(path, 320, 240, 10.0);
    // Grey levels 0, 40, ..., 200, drawn on the encoder's thread (one of another size).
    for (int i = 0; i < 6; ++i) {
      w.write([i] {
        return cv::Mat(i == 3 ? 120 : 240, i == 3 ? 160 : 320, CV_8UC3, cv::Scalar::all(40 * i));
      });
    }
    w.close();
    EXPECT_GE(w.encoderSeconds(), 0.0);
  }
  cv::VideoCapture cap(path);
  ASSERT_TRUE(cap.isOpened());
  cv::Mat f;
  for (int i = 0; i < 6; ++i) {
    ASSERT_TRUE(cap.read(f)) << "frame " << i;
    EXPECT_EQ(f.cols, 320);
    EXPECT_NEAR(cv::mean(f)[0], 40.0 * i, 6.0) << "frame " << i;
  }
  EXPECT_FALSE(cap.read(f));
  // A frame whose drawing throws: close() rethrows and leaves no file.
  const std::string bad = (dir / "bad.mp4").string();
  VideoWriter w(bad, 320, 240);
  w.write([]() -> cv::Mat { throw std::runtime_error("cannot draw"); });
  EXPECT_THROW(w.close(), std::runtime_error);
  EXPECT_FALSE(fs::exists(bad));
  EXPECT_FALSE(fs::exists(bad + ".partial.mp4"));
}

TEST(VideoWriter, WritesAReadableMp4OnlyWhenClosed) {
  const fs::path dir = fs::path(::testing::TempDir()) / "viz_video";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string path = (dir / "clip.mp4").string();
  {
    VideoWriter w(path, 320, 240, 10.0);
    for (int i = 0; i < 12; ++i) {
      w.write(cv::Mat(240, 320, CV_8UC3, cv::Scalar(20 * i, 100, 200)));
    }
    EXPECT_FALSE(fs::exists(path));  // still under its temporary name
    w.close();
  }
  ASSERT_TRUE(fs::exists(path));
  cv::VideoCapture cap(path);
  ASSERT_TRUE(cap.isOpened());
  int frames = 0;
  cv::Mat f;
  while (cap.read(f)) {
    EXPECT_EQ(f.cols, 320);
    ++frames;
  }
  EXPECT_EQ(frames, 12);
  // A discarded (or abandoned) video leaves nothing behind.
  {
    VideoWriter w((dir / "dropped.mp4").string(), 320, 240);
    w.write(cv::Mat(240, 320, CV_8UC3, cv::Scalar(0, 0, 0)));
    w.discard();
  }
  { VideoWriter w((dir / "abandoned.mp4").string(), 320, 240); }
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir)) files += e.is_regular_file();
  EXPECT_EQ(files, 1);
  EXPECT_THROW(VideoWriter((dir / "no/such/dir/x.mp4").string(), 320, 240), core::InputError);
}

}  // namespace
}  // namespace sonar::viz
