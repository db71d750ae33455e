#pragma once

// The tracker's view of people and objects in one video: what a pose
// estimator and an object detector report per frame (no identities, no
// truth), pixel boxes, and the start hint naming pitcher and batter.

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "tracker/core/coco_joints.h"

namespace lego {

// A pixel rectangle: left <= right, top <= bottom, image pixels (origin at the
// top-left pixel centre, x right, y down).
struct PixelBox {
  double left = 0, top = 0, right = 0, bottom = 0;
  double Width() const { return std::max(0.0, right - left); }
  double Height() const { return std::max(0.0, bottom - top); }
  double Area() const { return Width() * Height(); }
  Eigen::Vector2d Centre() const { return {0.5 * (left + right), 0.5 * (top + bottom)}; }
  // The box grown by `px` on every side (shrunk when negative, never inverted).
  PixelBox Padded(double px) const;
};

// Intersection over union of two boxes; 0 when either is empty.
double IntersectionOverUnion(const PixelBox& a, const PixelBox& b);

// One estimated joint. A joint the estimator did not find has confidence 0
// (OpenPose writes [0, 0, 0]); its pixel is then meaningless.
struct Keypoint2d {
  Eigen::Vector2d px{0, 0};
  double confidence = 0;
  bool Found() const { return confidence > 0; }
};

// One person as a pose estimator reports it, always in COCO-18 order whatever
// the source layout (BODY_25 and COCO-17 are mapped by joint name; joints the
// source lacks, such as COCO-17's neck, are left not found).
struct PersonPose {
  std::array<Keypoint2d, kNumCocoJoints> joints;
};

// All people of one frame, in the estimator's order (which carries no
// identity: it may change from frame to frame).
struct PoseFrame {
  int frame = 0;
  std::vector<PersonPose> people;
};

// The 12 body joints the tracker uses (paper appendix A): shoulders, elbows,
// wrists, hips, knees, ankles.
inline constexpr std::array<CocoJoint, 12> kBodyJoints = {
    CocoJoint::kRightShoulder, CocoJoint::kRightElbow, CocoJoint::kRightWrist,
    CocoJoint::kLeftShoulder,  CocoJoint::kLeftElbow,  CocoJoint::kLeftWrist,
    CocoJoint::kRightHip,      CocoJoint::kRightKnee,  CocoJoint::kRightAnkle,
    CocoJoint::kLeftHip,       CocoJoint::kLeftKnee,   CocoJoint::kLeftAnkle};

// The box over a person's found hips, shoulders, knees and ankles (the joints
// the paper's localization compares); nullopt when fewer than two are found.
// It has zero width or height when the found joints line up (its IoU with any
// box is then 0).
std::optional<PixelBox> TorsoLegBox(const PersonPose& person);

// How many of those 8 joints (shoulders, hips, knees, ankles) are found.
int TorsoLegJointCount(const PersonPose& person);

// One object detection (COCO results: bbox, category, score, frame).
struct Detection {
  int frame = 0;
  std::string category;  // "bat", "glove", "person", "ball", or "coco_<id>"
  PixelBox box;
  double score = 0;  // in [0, 1]
};

// Who is the pitcher and who the batter at the start, as pixel boxes in frame
// `frame` of the video (the paper's metadata). Either may be absent.
// The video a side file (poses, detections, start hint) belongs to, to check
// the file against: frame numbers below `frames`, boxes overlapping the
// width_px x height_px image. 0 means unknown, not checked.
struct VideoExtent {
  int width_px = 0, height_px = 0;
  int frames = 0;
};

// What a side file written by `render` says about where it belongs ("" when
// it does not say, as real tools' files do not).
struct SideFileInfo {
  std::string block;
  std::string play_id;
};

struct StartHint {
  int frame = 0;
  std::optional<PixelBox> pitcher;
  std::optional<PixelBox> batter;
};

}  // namespace lego
