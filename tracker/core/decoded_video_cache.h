#pragma once
// Grey frames of videos decoded once and kept, for callers that track the
// same videos many times (`tune` runs every trial on the same renders). Keyed
// by the path as given and the truncation rule. Thread-safe: concurrent
// callers of Get decode a video once between them. Memory is never released
// before the cache is destroyed: about width x height bytes per frame (a
// 336-frame 960x540 video is 174 MB).

#include <map>
#include <memory>
#include <mutex>
#include <opencv2/core.hpp>
#include <string>
#include <utility>
#include <vector>

#include "tracker/core/video_reader.h"

namespace lego {

struct DecodedVideo {
  VideoInfo info;
  // Read-only: every caller shares these buffers.
  std::vector<cv::Mat> grey_frames;
};

class DecodedVideoCache {
 public:
  // The video's frames, decoding it on the first call (ReadVideoGrey; its
  // InputError propagates and nothing is kept).
  std::shared_ptr<const DecodedVideo> Get(const std::string& path, const VideoReadOptions& options);
  // Number of videos decoded so far.
  int size() const;

 private:
  struct Entry {
    std::once_flag once;
    std::shared_ptr<const DecodedVideo> video;
  };
  mutable std::mutex mutex_;
  std::map<std::pair<std::string, bool>, std::shared_ptr<Entry>> entries_;
};

}  // namespace lego
