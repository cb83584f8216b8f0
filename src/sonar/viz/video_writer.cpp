#include "sonar/viz/video_writer.hpp"

#include <filesystem>

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "sonar/core/error.hpp"

namespace sonar::viz {

struct VideoWriter::Impl {
  cv::VideoWriter writer;
  std::string path, temp_path;
  cv::Size size;
  bool open = false;
};

VideoWriter::VideoWriter(const std::string& path, int width, int height, double fps)
    : impl_(std::make_unique<Impl>()) {
  impl_->path = path;
  // The extension stays .mp4 so the backend picks the container.
  impl_->temp_path = path + ".partial.mp4";
  impl_->size = {width, height};
  impl_->open = impl_->writer.open(impl_->temp_path, cv::CAP_FFMPEG,
                                   cv::VideoWriter::fourcc('m', 'p', '4', 'v'), fps,
                                   impl_->size, true);
  if (!impl_->open) throw core::InputError(path, "", "cannot open an MP4 video for writing");
}

VideoWriter::~VideoWriter() {
  if (impl_ && impl_->open) discard();
}

void VideoWriter::write(const cv::Mat& bgr) {
  if (!impl_->open) return;
  if (bgr.size() == impl_->size) {
    impl_->writer.write(bgr);
  } else {
    cv::Mat resized;
    cv::resize(bgr, resized, impl_->size);
    impl_->writer.write(resized);
  }
  ++frames_;
}

void VideoWriter::close() {
  if (!impl_->open) return;
  impl_->writer.release();
  impl_->open = false;
  std::filesystem::rename(impl_->temp_path, impl_->path);
}

void VideoWriter::discard() {
  if (!impl_->open) return;
  impl_->writer.release();
  impl_->open = false;
  std::error_code ec;
  std::filesystem::remove(impl_->temp_path, ec);
}

}  // namespace sonar::viz
