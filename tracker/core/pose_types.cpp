#include "tracker/core/pose_types.h"

#include <algorithm>
#include <limits>

namespace lego {

PixelBox PixelBox::Padded(double px) const {
  PixelBox b{left - px, top - px, right + px, bottom + px};
  // Shrinking past the centre collapses that axis onto the centre line.
  if (b.left > b.right) b.left = b.right = 0.5 * (left + right);
  if (b.top > b.bottom) b.top = b.bottom = 0.5 * (top + bottom);
  return b;
}

double IntersectionOverUnion(const PixelBox& a, const PixelBox& b) {
  const double area_a = a.Area();
  const double area_b = b.Area();
  if (!(area_a > 0) || !(area_b > 0)) return 0;
  const double w = std::min(a.right, b.right) - std::max(a.left, b.left);
  const double h = std::min(a.bottom, b.bottom) - std::max(a.top, b.top);
  if (!(w > 0) || !(h > 0)) return 0;
  const double inter = w * h;
  return inter / (area_a + area_b - inter);
}

namespace {

constexpr std::array<CocoJoint, 8> kBoxJoints = {
    CocoJoint::kRightShoulder, CocoJoint::kLeftShoulder, CocoJoint::kRightHip,
    CocoJoint::kLeftHip,       CocoJoint::kRightKnee,    CocoJoint::kLeftKnee,
    CocoJoint::kRightAnkle,    CocoJoint::kLeftAnkle};

}  // namespace

int TorsoLegJointCount(const PersonPose& person) {
  int found = 0;
  for (const CocoJoint j : kBoxJoints) found += person.joints[static_cast<int>(j)].Found();
  return found;
}

std::optional<PixelBox> TorsoLegBox(const PersonPose& person) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  PixelBox box{kInf, kInf, -kInf, -kInf};
  int found = 0;
  for (const CocoJoint j : kBoxJoints) {
    const Keypoint2d& k = person.joints[static_cast<int>(j)];
    if (!k.Found()) continue;
    ++found;
    box.left = std::min(box.left, k.px.x());
    box.right = std::max(box.right, k.px.x());
    box.top = std::min(box.top, k.px.y());
    box.bottom = std::max(box.bottom, k.px.y());
  }
  if (found < 2) return std::nullopt;
  return box;
}

}  // namespace lego
