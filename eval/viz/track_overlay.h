#pragma once

// What the tracker found, drawn over the video it found it in, so a person
// can check it: the ball track (a trail up to the frame and the frame's
// detection), the pitcher's and batter's filtered skeletons (12 body joints)
// and localized boxes, the bat from base to tip, the glove, and each event's
// name for half a second after its frame.

#include <opencv2/core.hpp>
#include <string>

#include "tracker/pipeline/track_result.h"

namespace lego {

// Draws block's results for `frame` over `bgr` (CV_8UC3, the video's size).
void DrawTrackOverlay(const BlockTrack& block, int frame, cv::Mat* bgr);

// Reads `block.video`, draws every frame and writes an H.264 MP4 at `path`
// (atomically: a failed run leaves nothing). Throws InputError when the
// video cannot be read.
void WriteTrackOverlayVideo(const BlockTrack& block, const std::string& path);

}  // namespace lego
