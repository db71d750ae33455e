#pragma once

#include <array>
#include <string_view>

namespace lego {

// The 18 COCO keypoints in OpenPose's COCO-18 output order. The tracker's 12
// body joints (shoulders, elbows, wrists, hips, knees, ankles) exist in
// COCO-18, BODY_25 and COCO-17 alike and are mapped by name.
enum class CocoJoint : int {
  kNose = 0,
  kNeck = 1,
  kRightShoulder = 2,
  kRightElbow = 3,
  kRightWrist = 4,
  kLeftShoulder = 5,
  kLeftElbow = 6,
  kLeftWrist = 7,
  kRightHip = 8,
  kRightKnee = 9,
  kRightAnkle = 10,
  kLeftHip = 11,
  kLeftKnee = 12,
  kLeftAnkle = 13,
  kRightEye = 14,
  kLeftEye = 15,
  kRightEar = 16,
  kLeftEar = 17,
};

inline constexpr int kNumCocoJoints = 18;

// The joint's index in COCO-18 order (a pose's array slot).
inline constexpr int CocoIndex(CocoJoint j) { return static_cast<int>(j); }

// OpenPose's names, in COCO-18 order.
inline constexpr std::array<std::string_view, kNumCocoJoints> kCocoJointNames = {
    "nose",       "neck",       "right_shoulder", "right_elbow", "right_wrist", "left_shoulder",
    "left_elbow", "left_wrist", "right_hip",      "right_knee",  "right_ankle", "left_hip",
    "left_knee",  "left_ankle", "right_eye",      "left_eye",    "right_ear",   "left_ear"};

inline constexpr std::string_view CocoJointName(CocoJoint j) {
  return kCocoJointNames[static_cast<int>(j)];
}

}  // namespace lego
