#include "sonar/viz/video_writer.hpp"

#include <condition_variable>
#include <deque>
#include <filesystem>
#include <mutex>
#include <thread>

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "sonar/core/error.hpp"

namespace sonar::viz {

// Frames are encoded on a thread of their own, so encoding overlaps the agent's next step; the
// queue is bounded so a slow encoder slows the producer instead of growing memory.
struct VideoWriter::Impl {
  cv::VideoWriter writer;
  std::string path, temp_path;
  cv::Size size;
  bool open = false;
  std::mutex mutex;
  std::condition_variable changed;
  std::deque<cv::Mat> queue;
  bool done = false;
  std::thread encoder;

  void run() {
    std::unique_lock<std::mutex> lock(mutex);
    while (true) {
      changed.wait(lock, [&] { return done || !queue.empty(); });
      if (queue.empty()) return;  // done and drained
      cv::Mat frame = std::move(queue.front());
      queue.pop_front();
      changed.notify_all();
      lock.unlock();
      writer.write(frame);
      lock.lock();
    }
  }
  void finish() {
    {
      std::lock_guard<std::mutex> lock(mutex);
      done = true;
    }
    changed.notify_all();
    if (encoder.joinable()) encoder.join();
    writer.release();
    open = false;
  }
};

VideoWriter::VideoWriter(const std::string& path, int width, int height, double fps)
    : impl_(std::make_unique<Impl>()) {
  impl_->path = path;
  // The extension stays .mp4 so the backend picks the container.
  impl_->temp_path = path + ".partial.mp4";
  impl_->size = {width, height};
  impl_->open =
      impl_->writer.open(impl_->temp_path, cv::CAP_FFMPEG,
                         cv::VideoWriter::fourcc('m', 'p', '4', 'v'), fps, impl_->size, true);
  if (!impl_->open) throw core::InputError(path, "", "cannot open an MP4 video for writing");
  impl_->encoder = std::thread([this] { impl_->run(); });
}

VideoWriter::~VideoWriter() {
  if (impl_ && impl_->open) discard();
}

void VideoWriter::write(const cv::Mat& bgr) {
  if (!impl_->open) return;
  cv::Mat frame;
  if (bgr.size() == impl_->size) {
    frame = bgr.clone();
  } else {
    cv::resize(bgr, frame, impl_->size);
  }
  std::unique_lock<std::mutex> lock(impl_->mutex);
  impl_->changed.wait(lock, [&] { return impl_->queue.size() < 8; });
  impl_->queue.push_back(std::move(frame));
  impl_->changed.notify_all();
  ++frames_;
}

void VideoWriter::close() {
  if (!impl_->open) return;
  impl_->finish();
  std::filesystem::rename(impl_->temp_path, impl_->path);
}

void VideoWriter::discard() {
  if (!impl_->open) return;
  impl_->finish();
  std::error_code ec;
  std::filesystem::remove(impl_->temp_path, ec);
}

}  // namespace sonar::viz
