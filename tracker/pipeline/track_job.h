#pragma once

#include <string>
#include <vector>

#include "tracker/core/decoded_video_cache.h"
#include "tracker/pipeline/track_result.h"
#include "tracker/pipeline/tracker_options.h"
#include "tracker/pipeline/tracker_options_source.h"

namespace lego {

struct TrackJobInput {
  // One video per block; a video's file stem names its block in cameras.json.
  std::vector<std::string> videos;
  // Calibration (legotracker.cameras/1); empty for uncalibrated footage, which
  // gives pixel tracks and frame indices but no metric speed.
  std::string cameras_file;
  // Per video (same order; may be shorter or empty): the pose estimator's
  // output (any layout ReadPoses reads), the object detections and the start
  // hint. An empty or missing entry means the file beside the video,
  // <dir>/<stem>.openpose.json, .detections.json, .hint.json, when it exists.
  // With poses and a hint the block also gets players, events and the bat.
  std::vector<std::string> openpose_files, detection_files, hint_files;
  // Track a video that decodes to fewer frames than its container declares
  // (VideoReadOptions::allow_truncated) instead of refusing it.
  bool allow_truncated = false;
  // Frames decoded by an earlier job (e.g. the previous `tune` trial on the
  // same renders), shared read-only; null: decode every video. With a cache,
  // a block's decode time is what the cache call took (0 when it hit).
  DecodedVideoCache* decoded_videos = nullptr;
  // Treat every calibrated block's clock offset as unknown (real rigs of
  // unsynchronised recorders): the multi-block fit estimates each against
  // the first block. Blocks that cameras.json marks unknown are estimated
  // either way.
  bool estimate_clock_offsets = false;
};

// Runs the ball pipeline on every video: decode, FMO-C, GBCV, release frame,
// single-camera plane speed; then the multi-block PITCHf/x fit when two or
// more calibrated blocks have a track. Never reads truth. Every input is
// checked before any video is decoded: InputError when a video is missing or
// does not match its camera (size, fps, name), when a side file names another
// block, size or fps than its video or holds a frame or box outside it, when
// the files come from different rendered plays (play_id), or when the options
// do not suit a block's frame rate. Each block is tracked with
// options.Resolve(its camera): calibrated blocks get camera-aware ball
// thresholds unless an overlay sets them.
TrackResult RunTrackJob(const TrackJobInput& input, const TrackerOptionsSource& options);
// Every block with exactly `options` (no camera-aware defaults).
TrackResult RunTrackJob(const TrackJobInput& input, const TrackerOptions& options);

}  // namespace lego
