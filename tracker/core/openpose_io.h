#pragma once

// Pose estimator output in the layouts real tools write, read into PoseFrames
// (COCO-18 order), and written in OpenPose's own layout by the simulator.
//
// Readable inputs (ReadPoses picks by what the path is):
//  - a folder of OpenPose per-frame files `<name>_<frame:012d>_keypoints.json`,
//    each {"version": 1.3, "people": [{"pose_keypoints_2d": [x0, y0, c0, ...]}]};
//    18 triples are COCO-18, 25 are BODY_25 (mapped by name); frames are
//    numbered by the 12-digit field of the file name;
//  - one file {"format": "legotracker.openpose/1", "frames": [{"frame": n,
//    "version": 1.3, "people": [...]}, ...], ...}: the same per-frame objects in
//    one list (what `render` writes as <block>.openpose.json);
//  - one OpenPose per-frame file on its own (frame from its name as above,
//    else 0);
//  - one COCO-17 keypoint results file: a JSON array of {"image_id": n,
//    "keypoints": [x, y, v] * 17, "score": s}, image_id taken as the frame
//    ("frame" is accepted instead), several entries per frame for several
//    people. A joint is found when v > 0 (a visibility flag 1/2 or a keypoint
//    score); every found joint's confidence is the person's score (1 when the
//    score is absent or 0), so estimators that give every joint a small score
//    rather than v = 0 report all 17 as found.
// Unknown keys (OpenPose's face and hand arrays, "category_id", ...) are
// ignored. Frame numbers above 10^7 are refused (the result is indexed by
// frame).

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "tracker/core/pose_types.h"

namespace lego {

// What a legotracker.openpose/1 file says about the video besides the poses.
struct OpenPoseFileInfo {
  std::string block;  // block name, "" for real footage
  double fps = 0;     // 0 when unknown
  int width_px = 0, height_px = 0;
  std::string play_id;  // the rendered play's identity (Scene::play_id), "" when unknown
};

// Reads poses from a folder or file as above. The result is indexed by frame:
// result[n].frame == n for every n up to the largest frame present; frames
// without data have no people. Throws InputError naming the file, the JSON
// path and what was expected (a keypoint array whose length is not 3 * 18 or
// 3 * 25 (3 * 17 for COCO-17), non-finite numbers, negative confidence,
// duplicate frames, an empty folder).
std::vector<PoseFrame> ReadPoses(const std::string& path);
// The same, also filling `info` (when not null) from a legotracker.openpose/1
// file; other sources leave it at its defaults (unknown).
std::vector<PoseFrame> ReadPoses(const std::string& path, OpenPoseFileInfo* info);
// The same, checked against the video the poses belong to: a frame number
// past its last frame is an error naming the file (and JSON path) and frame.
std::vector<PoseFrame> ReadPoses(const std::string& path, OpenPoseFileInfo* info,
                                 const VideoExtent& video);

// One OpenPose per-frame object {"people": [...]} as frame `frame`; errors
// name `where` (the file) and the JSON path.
PoseFrame PoseFrameFromOpenPoseJson(const nlohmann::json& doc, const std::string& where, int frame);

// One frame in OpenPose's own per-frame layout (COCO-18, version 1.3,
// "person_id": [-1], zeros for joints not found, and the empty face, hand and
// 3D arrays OpenPose writes when those outputs are off).
nlohmann::json PoseFrameToOpenPoseJson(const PoseFrame& frame);

// Writes a legotracker.openpose/1 file atomically (each frame as
// PoseFrameToOpenPoseJson plus "frame": frame.frame).
void WriteOpenPoseFile(const std::string& path, const std::vector<PoseFrame>& frames,
                       const OpenPoseFileInfo& info);

// `<name>_<frame:012d>_keypoints.json`, the name real OpenPose gives frame
// `frame` of video `name`.
std::string OpenPoseFrameFileName(const std::string& name, int frame);

// Writes one OpenPose per-frame file per frame into `dir` (created when
// missing), named as OpenPoseFrameFileName: what real OpenPose writes with
// --write_json, in COCO-18 order. Each file is written atomically.
void WriteOpenPoseFolder(const std::string& dir, const std::string& name,
                         const std::vector<PoseFrame>& frames);

}  // namespace lego
