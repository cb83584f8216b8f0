#include "sonar/viz/video_writer.hpp"

#include <chrono>
#include <condition_variable>
#include <deque>
#include <exception>
#include <filesystem>
#include <mutex>
#include <thread>

#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "sonar/core/error.hpp"

namespace sonar::viz {

// Frames are drawn and encoded on a thread of their own, so both overlap the agent's next step;
// the queue is bounded so a slow encoder slows the producer instead of growing memory.
namespace {
/// Frames waiting for the encoder: enough to ride out the steps where the agent is busy.
constexpr std::size_t kQueueFrames = 16;
}  // namespace

struct VideoWriter::Impl {
  cv::VideoWriter writer;
  std::string path, temp_path;
  cv::Size size;
  bool open = false;
  std::mutex mutex;
  std::condition_variable changed;
  std::deque<std::function<cv::Mat()>> queue;
  bool done = false;
  double busy_s = 0.0;       ///< Encoder thread's drawing and encoding time.
  std::exception_ptr error;  ///< The first failure of a draw or write, rethrown by close().
  std::thread encoder;

  void encode(const cv::Mat& frame) {
    if (frame.size() == size) {
      writer.write(frame);
      return;
    }
    cv::Mat resized;
    cv::resize(frame, resized, size);
    writer.write(resized);
  }
  void run() {
    // The lowest priority: drawing and encoding take the CPU time the agent and the renderer
    // leave idle instead of competing with them (on Linux, a thread's nice value is its own).
    setpriority(PRIO_PROCESS, static_cast<id_t>(syscall(SYS_gettid)), 19);
    std::unique_lock<std::mutex> lock(mutex);
    while (true) {
      changed.wait(lock, [&] { return done || !queue.empty(); });
      if (queue.empty()) return;  // done and drained
      const std::function<cv::Mat()> draw = std::move(queue.front());
      queue.pop_front();
      changed.notify_all();
      lock.unlock();
      const auto t0 = std::chrono::steady_clock::now();
      try {
        if (!error) encode(draw());
      } catch (...) {
        error = std::current_exception();
      }
      const std::chrono::duration<double> took = std::chrono::steady_clock::now() - t0;
      lock.lock();
      busy_s += took.count();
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
  write([frame = bgr.clone()] { return frame; });
}

void VideoWriter::write(std::function<cv::Mat()> draw) {
  if (!impl_->open) return;
  std::unique_lock<std::mutex> lock(impl_->mutex);
  impl_->changed.wait(lock, [&] { return impl_->queue.size() < kQueueFrames; });
  impl_->queue.push_back(std::move(draw));
  impl_->changed.notify_all();
  ++frames_;
}

double VideoWriter::encoderSeconds() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->busy_s;
}

void VideoWriter::close() {
  if (!impl_->open) return;
  impl_->finish();
  if (impl_->error) {
    std::error_code ec;
    std::filesystem::remove(impl_->temp_path, ec);
    std::rethrow_exception(impl_->error);
  }
  std::filesystem::rename(impl_->temp_path, impl_->path);
}

void VideoWriter::discard() {
  if (!impl_->open) return;
  impl_->finish();
  std::error_code ec;
  std::filesystem::remove(impl_->temp_path, ec);
}

}  // namespace sonar::viz
