#include "tracker/core/video_reader.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <filesystem>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "tracker/core/input_error.h"

namespace lego {
namespace {

cv::VideoCapture OpenVideo(const std::string& path) {
  if (!std::filesystem::is_regular_file(path)) {
    throw InputError(path, "no such file; expected a video (e.g. MP4)");
  }
  cv::VideoCapture capture(path, cv::CAP_FFMPEG);
  if (!capture.isOpened()) throw InputError(path, "cannot open as a video; expected MP4/AVI/MKV");
  return capture;
}

int DeclaredFrameCount(const cv::VideoCapture& capture) {
  const double n = capture.get(cv::CAP_PROP_FRAME_COUNT);
  return std::isfinite(n) && n > 0 && n < 1e9 ? static_cast<int>(std::lround(n)) : 0;
}

std::vector<cv::Mat> ReadVideo(const std::string& path, bool grey, VideoInfo* info,
                               const VideoReadOptions& options) {
  cv::VideoCapture capture = OpenVideo(path);
  const int declared = DeclaredFrameCount(capture);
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
  const int decoded = static_cast<int>(frames.size());
  if (declared > 0 && decoded + 1 < declared) {
    const std::string what =
        fmt::format("decoded {} of the {} frames its container declares", decoded, declared);
    if (!options.allow_truncated) {
      throw InputError(path, what +
                                 "; the file is cut short or damaged (expected every "
                                 "declared frame; --allow-truncated uses the frames that decode)");
    }
    spdlog::warn("{}: {}; using those (--allow-truncated)", path, what);
  }
  if (info) {
    info->declared_frame_count = declared;
    info->width = frames.front().cols;
    info->height = frames.front().rows;
    info->fps = capture.get(cv::CAP_PROP_FPS);
    info->frame_count = static_cast<int>(frames.size());
  }
  return frames;
}

}  // namespace

VideoInfo ProbeVideo(const std::string& path) {
  cv::VideoCapture capture = OpenVideo(path);
  VideoInfo info;
  info.width = static_cast<int>(capture.get(cv::CAP_PROP_FRAME_WIDTH));
  info.height = static_cast<int>(capture.get(cv::CAP_PROP_FRAME_HEIGHT));
  info.fps = capture.get(cv::CAP_PROP_FPS);
  info.declared_frame_count = DeclaredFrameCount(capture);
  info.frame_count = info.declared_frame_count;
  return info;
}

std::vector<cv::Mat> ReadVideoGrey(const std::string& path, VideoInfo* info,
                                   const VideoReadOptions& options) {
  return ReadVideo(path, true, info, options);
}

std::vector<cv::Mat> ReadVideoBgr(const std::string& path, VideoInfo* info,
                                  const VideoReadOptions& options) {
  return ReadVideo(path, false, info, options);
}

}  // namespace lego
