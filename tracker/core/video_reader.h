#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace lego {

// Properties of a video file as its container reports them.
struct VideoInfo {
  int width = 0;
  int height = 0;
  double fps = 0;
  int frame_count = 0;  // frames actually decoded by ReadVideoGrey / ReadVideo
};

// Decodes every frame of a video (OpenCV FFmpeg backend) to 8-bit grey.
// Throws InputError naming the file when it is missing, not a video, or empty.
std::vector<cv::Mat> ReadVideoGrey(const std::string& path, VideoInfo* info);

// Decodes every frame as 8-bit BGR.
std::vector<cv::Mat> ReadVideoBgr(const std::string& path, VideoInfo* info);

}  // namespace lego
