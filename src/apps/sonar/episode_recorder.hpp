#pragma once

#include <atomic>
#include <memory>
#include <string>

#include "sonar/eval/runner.hpp"

namespace sonar::apps {

/// Which episodes `sonar eval --video` records.
enum class VideoMode { kNone, kFailures, kAll };
/// "none", "failures" or "all"; throws core::InputError naming `flag` otherwise.
VideoMode videoModeFromName(const std::string& name, const std::string& flag);

struct RecorderOptions {
  VideoMode mode = VideoMode::kNone;
  std::string out_dir;      ///< videos/ and trajectories/ go here.
  bool key_panels = false;  ///< Also write panels/<id>_{low_sci,high_sci,lock}.png.
  double fps = 8.0;
};

/// Where the recorder's time goes (for the overhead measurement), shared by all workers.
struct RecorderStats {
  std::atomic<long long> microseconds{0};          ///< On the agent's threads: copies, pictures.
  std::atomic<long long> encoder_microseconds{0};  ///< On the encoders': drawing, encoding.
  std::atomic<int> frames{0};
  std::atomic<int> videos{0};
};

/// An observer factory writing, per kept episode, videos/<id>.mp4 (one panel per step, see
/// viz::drawStepPanel) and trajectories/<id>.png (the path over the ground-truth house; in a
/// house of several floors also trajectories/<id>_floor<k>.png per floor the body was on).
/// Null factory for VideoMode::kNone.
eval::ObserverFactory makeRecorder(const RecorderOptions& options,
                                   std::shared_ptr<RecorderStats> stats);

}  // namespace sonar::apps
