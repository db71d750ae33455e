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
  // Frames the container declares (0 when it does not say); ProbeVideo's
  // count, and what a decode is checked against.
  int declared_frame_count = 0;
};

struct VideoReadOptions {
  // A video that decodes to fewer frames than its container declares (a file
  // cut short, a copy that did not finish) is an error unless this is set;
  // then the frames that decode are used, with a warning. One frame short is
  // tolerated always: containers that only give a duration round it.
  bool allow_truncated = false;
};

// Opens a video and reads what its container says (size, fps, declared frame
// count) without decoding it: for checking side files before the long work.
// frame_count is the declared count. Throws InputError as ReadVideoGrey.
VideoInfo ProbeVideo(const std::string& path);

// Decodes every frame of a video (OpenCV FFmpeg backend) to 8-bit grey.
// Throws InputError naming the file when it is missing, not a video, or empty.
std::vector<cv::Mat> ReadVideoGrey(const std::string& path, VideoInfo* info,
                                   const VideoReadOptions& options = {});

// Decodes every frame as 8-bit BGR.
std::vector<cv::Mat> ReadVideoBgr(const std::string& path, VideoInfo* info,
                                  const VideoReadOptions& options = {});

}  // namespace lego
