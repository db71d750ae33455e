#include "tracker/core/decoded_video_cache.h"

namespace lego {

std::shared_ptr<const DecodedVideo> DecodedVideoCache::Get(const std::string& path,
                                                           const VideoReadOptions& options) {
  std::shared_ptr<Entry> entry;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    std::shared_ptr<Entry>& slot = entries_[{path, options.allow_truncated}];
    if (!slot) slot = std::make_shared<Entry>();
    entry = slot;
  }
  // A throwing decode leaves the flag unset, so the next caller tries again
  // (and sees the same error).
  std::call_once(entry->once, [&] {
    auto video = std::make_shared<DecodedVideo>();
    video->grey_frames = ReadVideoGrey(path, &video->info, options);
    entry->video = std::move(video);
  });
  return entry->video;
}

int DecodedVideoCache::size() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  int n = 0;
  for (const auto& [key, entry] : entries_) n += entry->video ? 1 : 0;
  return n;
}

}  // namespace lego
