#include "tracker/core/video_reader.h"

#include <filesystem>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "tracker/core/input_error.h"

namespace lego {
namespace {

std::vector<cv::Mat> ReadVideo(const std::string& path, bool grey, VideoInfo* info) {
  if (!std::filesystem::is_regular_file(path)) {
    throw InputError(path, "no such file; expected a video (e.g. MP4)");
  }
  cv::VideoCapture capture(path, cv::CAP_FFMPEG);
  if (!capture.isOpened()) throw InputError(path, "cannot open as a video; expected MP4/AVI/MKV");
  std::vector<cv::Mat> frames;
  cv::Mat frame;
  while (capture.read(frame)) {
    if (frame.empty()) break;
    cv::Mat out;
    if (grey) {
      if (frame.channels() == 3) {
        cv::cvtColor(frame, out, cv::COLOR_BGR2GRAY);
      } else {
        out = frame.clone();
      }
    } else {
      out = frame.clone();
    }
    frames.push_back(out);
  }
  if (frames.empty()) throw InputError(path, "video has no decodable frames");
  if (info) {
    info->width = frames.front().cols;
    info->height = frames.front().rows;
    info->fps = capture.get(cv::CAP_PROP_FPS);
    info->frame_count = static_cast<int>(frames.size());
  }
  return frames;
}

}  // namespace

std::vector<cv::Mat> ReadVideoGrey(const std::string& path, VideoInfo* info) {
  return ReadVideo(path, true, info);
}

std::vector<cv::Mat> ReadVideoBgr(const std::string& path, VideoInfo* info) {
  return ReadVideo(path, false, info);
}

}  // namespace lego
