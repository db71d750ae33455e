#pragma once

#include <Eigen/Core>
#include <array>
#include <vector>

#include "tracker/core/coco_joints.h"

namespace lego {

// World positions of the 18 COCO joints (metres, PITCHf/x world frame), indexed
// by static_cast<int>(CocoJoint).
using Pose3d = std::array<Eigen::Vector3d, kNumCocoJoints>;

// Segment lengths of a body as fractions of its standing height (Winter 2009,
// after Drillis & Contini). Every length is a fixed multiple of height_m, so two
// bodies of the same height have identical bones.
struct BodyProportions {
  double height_m = 1.88;

  // Shoulder joint centre to elbow joint centre, m.
  double UpperArm() const;
  // Elbow joint centre to wrist joint centre, m.
  double Forearm() const;
  // Hip joint centre to knee joint centre, m.
  double Thigh() const;
  // Knee joint centre to ankle joint centre, m.
  double Shank() const;
  // Distance between the two hip joint centres, m.
  double HipWidth() const;
  // Distance between the two shoulder joint centres, m.
  double ShoulderWidth() const;
  // Hip centre (midpoint of the hips) to the neck (midpoint of the shoulders), m.
  double TrunkLength() const;
  // Height of the ankle joint centre above the sole of the foot, m.
  double AnkleHeight() const;

  // Throws InputError naming "height_m" unless it is finite and in [0.5, 2.6].
  void Check() const;
};

// A body configuration authored by targets. SolvePose places the trunk rigidly
// from the pelvis and the trunk angles, then two-bone IK places the knees and
// elbows so that every bone keeps its length exactly.
struct BodyTargets {
  Eigen::Vector3d pelvis_m = Eigen::Vector3d::Zero();  // midpoint of the hip joints
  double pelvis_yaw_rad = 0;  // direction the hips face, measured from +y toward +x (0 faces +y)
  double trunk_yaw_rad = 0;   // direction the shoulders face (world), same convention
  double trunk_pitch_rad =
      0;  // forward lean of the trunk from vertical (positive leans toward the facing direction)
  double trunk_roll_rad = 0;  // sideways tilt (positive lowers the right shoulder)
  // IK targets for the ankle and wrist joint centres; clamped to the limb's reach.
  Eigen::Vector3d left_ankle_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d right_ankle_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d left_wrist_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d right_wrist_m = Eigen::Vector3d::Zero();
  // Direction the knee / elbow bends toward (world; need not be unit length).
  Eigen::Vector3d left_knee_pole{0, 1, 0}, right_knee_pole{0, 1, 0};
  Eigen::Vector3d left_elbow_pole{0, 0, -1}, right_elbow_pole{0, 0, -1};
  double head_yaw_rad = 0;  // head turn relative to the trunk (positive toward the right shoulder)
  double head_pitch_rad = 0;  // head nod relative to the trunk (positive looks down)
};

// Solves the pose for `targets`. Guarantees: hips at pelvis_m ± HipWidth()/2
// along the pelvis's lateral axis; shoulders at the neck ± ShoulderWidth()/2,
// the neck TrunkLength() from the pelvis along the trunk axis; thigh, shank,
// upper-arm and forearm lengths exact (to rounding); a reachable ankle or wrist
// target is hit exactly, one beyond full reach is replaced by the point at full
// reach on the ray from the hip/shoulder toward it (one closer than
// |upper - lower| by the point at that distance on the same ray);
// each knee/elbow lies in the plane of its limb and pole, on the pole's side.
// Face points (nose, eyes, ears) follow the head's orientation (neck + trunk +
// head angles) at fixed offsets scaled by height.
Pose3d SolvePose(const BodyProportions& proportions, const BodyTargets& targets);

// The mirror image across the plane x = 0 with left and right swapped: a
// right-hander's (or right-handed batter's) targets become the left-hander's.
// SolvePose of the mirrored targets is the mirrored pose.
BodyTargets MirrorTargetsAcrossX0(const BodyTargets& targets);

// Interpolates two target sets: positions and pole vectors linearly, angles by
// the shortest arc. w = 0 gives a, w = 1 gives b; w is not clamped. With a
// weight that is C1 in time the blended motion has continuous velocity.
BodyTargets Blend(const BodyTargets& a, const BodyTargets& b, double w);

// A keyframed motion: targets at increasing times, C1-smooth in between
// (cubic Hermite per component; Fritsch–Butland monotone tangents, so a value
// equal at consecutive keys stays exactly constant between them and nothing
// overshoots the keys; zero tangents at the first and last key), held constant
// before the first and after the last key. Angles are unwrapped to the
// shortest arc between consecutive keys.
class KeyframedBody {
 public:
  // Adds a key. Keys must be added at strictly increasing times (throws
  // InputError naming "t_s" otherwise, or when t_s is not finite).
  void AddKey(double t_s, const BodyTargets& targets);
  // Targets at t_s; exactly the key's targets at a key time. Requires a key.
  BodyTargets TargetsAt(double t_s) const;
  // SolvePose(proportions, TargetsAt(t_s)).
  Pose3d PoseAt(const BodyProportions& proportions, double t_s) const;
  // Time of the first / last key (0 when there are no keys).
  double FirstTime() const;
  double LastTime() const;

 private:
  std::vector<double> times_;
  std::vector<BodyTargets> keys_;
};

// One capsule of the body volume: the segment a_m-b_m swept by a sphere of
// radius_m, spanning joints joint_a and joint_b (CocoJoint indices; equal for a
// sphere such as the head).
struct BodyCapsule {
  int joint_a, joint_b;
  double radius_m;
  Eigen::Vector3d a_m, b_m;
};

// Body volume for rendering and occlusion: torso (hip-to-shoulder sides plus a
// core capsule, tagged kNeck at both ends since the mid-hip is not a COCO
// joint), upper and lower arms and legs, neck (kNeck-kNose), head sphere
// (kNose-kNose, enclosing the face points) and flat feet (ankle-ankle, the
// sole AnkleHeight() below the ankle, pointing where the knee points); radii
// proportional to height. The set and order of capsules is the same for
// every pose.
std::vector<BodyCapsule> BodyCapsules(const BodyProportions& proportions, const Pose3d& pose);

// Largest radius of a capsule tagged with joint `joint` (face points: the
// head's), a visibility tolerance, m. 0 for an index outside
// [0, kNumCocoJoints).
double JointRadius(const BodyProportions& proportions, int joint);

}  // namespace lego
