#pragma once

#include <functional>
#include <memory>
#include <string>

#include <opencv2/core.hpp>

namespace sonar::viz {

/// Writes BGR frames of one fixed size to an MP4 file (OpenCV's FFmpeg backend, MPEG-4 part 2).
/// The file is written under a temporary name and appears at `path` only on close(), so an
/// interrupted run leaves no half-written video; discard() removes it instead.
class VideoWriter {
 public:
  /// Throws core::InputError naming `path` when the file cannot be opened for writing.
  VideoWriter(const std::string& path, int width, int height, double fps = 10.0);
  ~VideoWriter();
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  /// Appends a frame; frames of another size are resized.
  void write(const cv::Mat& bgr);
  /// Appends the frame `draw` returns, called later on the encoder's thread (so drawing, like
  /// encoding, overlaps the caller's next step). `draw` must own what it reads.
  void write(std::function<cv::Mat()> draw);
  int frames() const { return frames_; }
  /// Time the encoder's thread spent drawing and encoding [s]; complete after close/discard.
  double encoderSeconds() const;
  /// Finishes the file and moves it to its final path.
  void close();
  /// Drops the video (e.g. a successful episode under --video failures).
  void discard();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int frames_ = 0;
};

}  // namespace sonar::viz
