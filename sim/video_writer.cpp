#include "sim/video_writer.h"

#include <cstdlib>
#include <filesystem>

#include "tracker/core/input_error.h"

namespace lego {

void VideoEncodingOptions::Check() const {
  if (crf < 0 || crf > 51) throw InputError("video.crf", "expected an integer in [0, 51]");
}

VideoFileWriter::VideoFileWriter(const std::string& path, double fps, cv::Size size,
                                 const VideoEncodingOptions& options)
    : path_(path), size_(size) {
  options.Check();
  namespace fs = std::filesystem;
  const fs::path target(path);
  if (target.has_parent_path()) fs::create_directories(target.parent_path());
  // OpenCV reads encoder options from this variable when the writer opens.
  // One encoder thread keeps the bitstream identical from run to run.
  const std::string encoder_options = "crf;" + std::to_string(options.crf) + "|threads;1";
  ::setenv("OPENCV_FFMPEG_WRITER_OPTIONS", encoder_options.c_str(), 1);
  writer_.open(path_, cv::CAP_FFMPEG, cv::VideoWriter::fourcc('a', 'v', 'c', '1'), fps,
               size, true);
  ::unsetenv("OPENCV_FFMPEG_WRITER_OPTIONS");
  if (!writer_.isOpened()) {
    throw InputError(path, "cannot open an H.264 video writer (is FFmpeg with libx264 installed?)");
  }
}

VideoFileWriter::~VideoFileWriter() {
  if (!closed_) {
    writer_.release();
    std::error_code ec;
    std::filesystem::remove(path_, ec);
  }
}

void VideoFileWriter::Write(const cv::Mat& bgr) {
  if (bgr.type() != CV_8UC3 || bgr.size() != size_) {
    throw std::logic_error("VideoFileWriter::Write: frame must be CV_8UC3 of the opened size");
  }
  writer_.write(bgr);
}

void VideoFileWriter::Close() {
  writer_.release();
  closed_ = true;
}

}  // namespace lego
