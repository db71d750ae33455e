#pragma once

// Object detector output (COCO results layout) and the start hint.
//
// Detections: a JSON array of {"frame": n, "category": "bat", "bbox": [x, y,
// w, h], "score": s} (COCO results; "image_id" is accepted for "frame", and
// "category_id" 1/2/3 for person/bat/glove when "category" is absent), or
// {"format": "legotracker.detections/1", "block": ..., "detections": [...]}
// holding the same array (what `render` writes as <block>.detections.json).
//
// Hint: {"format": "legotracker.hint/1" (optional), "frame": 0 (optional),
// "pitcher": {"left", "top", "right", "bottom"}, "batter": {...}}, either role
// optional but not both.

#include <string>
#include <vector>

#include "tracker/core/pose_types.h"

namespace lego {

// Throws InputError naming the file, the JSON path and what was expected
// (w or h < 0, score outside [0, 1], non-finite numbers, negative frame).
std::vector<Detection> ReadDetections(const std::string& path);
void WriteDetectionsFile(const std::string& path, const std::vector<Detection>& detections,
                         const std::string& block);

StartHint ReadStartHint(const std::string& path);
void WriteStartHintFile(const std::string& path, const StartHint& hint);

}  // namespace lego
