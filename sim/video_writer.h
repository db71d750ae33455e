#pragma once

#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>
#include <string>

namespace lego {

// How the rendered frames are compressed.
struct VideoEncodingOptions {
  // H.264 constant rate factor: 0 is lossless, 17-18 visually lossless, 23 is
  // x264's default. Lower keeps the faint ball streak intact at the cost of size.
  int crf = 16;
  void Check() const;
};

// Writes an MP4 (H.264 through OpenCV's FFmpeg backend). Destroying the
// writer without Close() deletes the partial file; write into an OutputStage
// so that a finished file only appears when the whole job succeeds.
class VideoFileWriter {
 public:
  VideoFileWriter(const std::string& path, double fps, cv::Size size,
                  const VideoEncodingOptions& options);
  ~VideoFileWriter();
  VideoFileWriter(const VideoFileWriter&) = delete;
  VideoFileWriter& operator=(const VideoFileWriter&) = delete;

  // Appends one CV_8UC3 BGR frame of the size given at construction.
  void Write(const cv::Mat& bgr);
  // Finishes the file (the trailer is written here; before it the MP4 is unreadable).
  void Close();

 private:
  std::string path_;
  cv::Size size_;
  cv::VideoWriter writer_;
  bool closed_ = false;
};

}  // namespace lego
