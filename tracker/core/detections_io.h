#pragma once

// Object detector output (COCO results layout) and the start hint.
//
// Detections: a JSON array of {"frame": n, "category": "bat", "bbox": [x, y,
// w, h], "score": s} (COCO results; "image_id" is accepted for "frame"; when
// "category" is absent, COCO's "category_id" is used: 1 person, 37 ball,
// 39 bat, 40 glove, any other id n becomes "coco_n"; COCO's names "baseball
// bat", "baseball glove" and "sports ball" become "bat", "glove" and "ball"),
// or {"format": "legotracker.detections/1", "block": ..., "detections": [...]}
// holding the same array (what `render` writes as <block>.detections.json).
// Other keys are ignored. The result is sorted by frame, file order kept
// within a frame.
//
// Hint: {"format": "legotracker.hint/1" (optional), "frame": 0 (optional),
// "block" and "play_id" (optional, what `render` writes),
// "pitcher": {"left", "top", "right", "bottom"}, "batter": {...}}, either role
// optional but not both absent ("Pitcher" and "Batter", the paper's metadata
// spelling, are accepted too). Boxes need right > left and bottom > top; an
// unknown key is an error (a misspelt role would otherwise vanish).

#include <string>
#include <vector>

#include "tracker/core/pose_types.h"

namespace lego {

// Throws InputError naming the file, the JSON path and what was expected
// (w or h < 0, score missing or outside [0, 1], non-finite numbers, negative
// frame).
std::vector<Detection> ReadDetections(const std::string& path);
// The same, checked against the video: a frame past its last or a box wholly
// outside its image is an error naming the file and JSON path; `info` (when
// not null) gets the file's block and play_id.
std::vector<Detection> ReadDetections(const std::string& path, const VideoExtent& video,
                                      SideFileInfo* info);
// Writes a legotracker.detections/1 file atomically (bbox as COCO's
// [left, top, width, height]).
void WriteDetectionsFile(const std::string& path, const std::vector<Detection>& detections,
                         const std::string& block, const std::string& play_id = "");

// No box coordinate or size (detections, hint) may exceed this many pixels
// in magnitude: larger values are no image position.
constexpr double kMaxBoxCoordinatePx = 100000;

// Throws InputError naming the file and the JSON path (no role, an empty or
// inverted box, a negative frame, an unknown key, a wrong "format").
StartHint ReadStartHint(const std::string& path);
// The same, checked against the video (the hint frame in it, each box
// overlapping its image); `info` gets the optional "block" and "play_id".
StartHint ReadStartHint(const std::string& path, const VideoExtent& video, SideFileInfo* info);
// Writes atomically, with "format": "legotracker.hint/1" (and "block",
// "play_id" when not empty).
void WriteStartHintFile(const std::string& path, const StartHint& hint,
                        const SideFileInfo& info = {});

}  // namespace lego
