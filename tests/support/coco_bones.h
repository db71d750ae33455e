#pragma once
// The rigid pairs of COCO joints of our skeleton, for tests that check that a
// motion keeps every bone at its length (header-only; tests only).

#include <utility>
#include <vector>

#include "tracker/core/coco_joints.h"

namespace lego::test {

// The limb bones, the hip and shoulder girdles, the neck against both
// shoulders, and the head points (nose, eyes, ears) against the neck and each
// other. Every pair here is one rigid segment of sim/people/skeleton.
inline const std::vector<std::pair<CocoJoint, CocoJoint>>& RigidCocoBones() {
  using C = CocoJoint;
  static const std::vector<std::pair<C, C>> bones = {{C::kLeftShoulder, C::kLeftElbow},
                                                     {C::kLeftElbow, C::kLeftWrist},
                                                     {C::kRightShoulder, C::kRightElbow},
                                                     {C::kRightElbow, C::kRightWrist},
                                                     {C::kLeftHip, C::kLeftKnee},
                                                     {C::kLeftKnee, C::kLeftAnkle},
                                                     {C::kRightHip, C::kRightKnee},
                                                     {C::kRightKnee, C::kRightAnkle},
                                                     {C::kLeftHip, C::kRightHip},
                                                     {C::kLeftShoulder, C::kRightShoulder},
                                                     {C::kNeck, C::kLeftShoulder},
                                                     {C::kNeck, C::kRightShoulder},
                                                     {C::kNeck, C::kNose},
                                                     {C::kNose, C::kLeftEye},
                                                     {C::kRightEye, C::kRightEar}};
  return bones;
}

}  // namespace lego::test
