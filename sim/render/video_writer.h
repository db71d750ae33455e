#pragma once

#include <memory>
#include <opencv2/core.hpp>
#include <string>

#include "sim/scene/render_options.h"

namespace lego {

// Writes an MP4 with H.264 through libavformat/libavcodec (FFmpeg's
// libraries, in-process). The encoder runs on one thread with bit-exact
// flags and without x264's AVX-512 code (which reads heap memory it never
// wrote), so the same frames give the same bytes on every run and thread
// count, whatever the process allocated before.
// Destroying the writer without Close() deletes the partial file; write into
// an OutputStage so that a finished file only appears when the whole job
// succeeds.
class VideoFileWriter {
 public:
  // Throws InputError naming `path` when the file cannot be created, the size
  // is odd with a lossy CRF (4:2:0 needs even sides) or the encoder is missing.
  VideoFileWriter(const std::string& path, double fps, cv::Size size,
                  const VideoEncodingOptions& options);
  ~VideoFileWriter();
  VideoFileWriter(const VideoFileWriter&) = delete;
  VideoFileWriter& operator=(const VideoFileWriter&) = delete;

  // Appends one CV_8UC3 BGR frame of the size given at construction.
  void Write(const cv::Mat& bgr);
  // Flushes the encoder and writes the trailer (before it the MP4 is unreadable).
  void Close();

 private:
  struct Encoder;
  std::string path_;
  cv::Size size_;
  std::unique_ptr<Encoder> encoder_;
  bool closed_ = false;
};

}  // namespace lego
