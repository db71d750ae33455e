#include "sim/people/skeleton.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <pcg_random.hpp>
#include <set>

#include "tracker/core/input_error.h"
#include "tracker/core/units.h"

namespace lego {
namespace {

double U(pcg32& rng, double a, double b) { return a + (b - a) * (rng() / 4294967296.0); }

Eigen::Vector3d RandomUnit(pcg32& rng) {
  for (;;) {
    Eigen::Vector3d v(U(rng, -1, 1), U(rng, -1, 1), U(rng, -1, 1));
    if (v.norm() > 0.1 && v.norm() < 1) return v.normalized();
  }
}

// A standing body facing +y with arms hanging, for a person of height h.
BodyTargets Standing(const BodyProportions& p) {
  BodyTargets t;
  t.pelvis_m = Eigen::Vector3d(0, 0, p.AnkleHeight() + p.Thigh() + p.Shank());
  t.left_ankle_m = Eigen::Vector3d(-0.5 * p.HipWidth(), 0, p.AnkleHeight());
  t.right_ankle_m = Eigen::Vector3d(0.5 * p.HipWidth(), 0, p.AnkleHeight());
  const double shoulder_z = t.pelvis_m.z() + p.TrunkLength();
  t.left_wrist_m =
      Eigen::Vector3d(-0.5 * p.ShoulderWidth(), 0, shoulder_z - 0.9 * (p.UpperArm() + p.Forearm()));
  t.right_wrist_m =
      Eigen::Vector3d(0.5 * p.ShoulderWidth(), 0, shoulder_z - 0.9 * (p.UpperArm() + p.Forearm()));
  return t;
}

void ExpectBonesExact(const BodyProportions& p, const Pose3d& pose, double tol) {
  auto len = [&](CocoJoint a, CocoJoint b) {
    return (pose[CocoIndex(a)] - pose[CocoIndex(b)]).norm();
  };
  EXPECT_NEAR(len(CocoJoint::kRightShoulder, CocoJoint::kRightElbow), p.UpperArm(), tol);
  EXPECT_NEAR(len(CocoJoint::kLeftShoulder, CocoJoint::kLeftElbow), p.UpperArm(), tol);
  EXPECT_NEAR(len(CocoJoint::kRightElbow, CocoJoint::kRightWrist), p.Forearm(), tol);
  EXPECT_NEAR(len(CocoJoint::kLeftElbow, CocoJoint::kLeftWrist), p.Forearm(), tol);
  EXPECT_NEAR(len(CocoJoint::kRightHip, CocoJoint::kRightKnee), p.Thigh(), tol);
  EXPECT_NEAR(len(CocoJoint::kLeftHip, CocoJoint::kLeftKnee), p.Thigh(), tol);
  EXPECT_NEAR(len(CocoJoint::kRightKnee, CocoJoint::kRightAnkle), p.Shank(), tol);
  EXPECT_NEAR(len(CocoJoint::kLeftKnee, CocoJoint::kLeftAnkle), p.Shank(), tol);
  EXPECT_NEAR(len(CocoJoint::kLeftHip, CocoJoint::kRightHip), p.HipWidth(), tol);
  EXPECT_NEAR(len(CocoJoint::kLeftShoulder, CocoJoint::kRightShoulder), p.ShoulderWidth(), tol);
}

TEST(Skeleton, ProportionsScaleWithHeightAndAddUpToAStandingBody) {
  BodyProportions a, b;
  a.height_m = 1.70;
  b.height_m = 2.04;
  EXPECT_NEAR(b.Thigh() / a.Thigh(), 1.2, 1e-12);
  EXPECT_NEAR(b.UpperArm() / a.UpperArm(), 1.2, 1e-12);
  // Shoulder height of a standing person is about 0.82 of the height
  // (anthropometric tables put it at 0.80-0.83).
  const double shoulder = a.AnkleHeight() + a.Shank() + a.Thigh() + a.TrunkLength();
  EXPECT_GT(shoulder / a.height_m, 0.79);
  EXPECT_LT(shoulder / a.height_m, 0.84);
  // Arm span from shoulder to wrist ~0.33 H; shoulders wider than hips.
  EXPECT_NEAR((a.UpperArm() + a.Forearm()) / a.height_m, 0.33, 0.02);
  EXPECT_GT(a.ShoulderWidth(), a.HipWidth());
}

TEST(Skeleton, ProportionsCheckNamesHeight) {
  BodyProportions p;
  p.height_m = 0.2;
  try {
    p.Check();
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("height_m"), std::string::npos);
  }
  p.height_m = std::nan("");
  EXPECT_THROW(p.Check(), InputError);
  p.height_m = 1.88;
  EXPECT_NO_THROW(p.Check());
}

TEST(Skeleton, SolvePoseHitsReachableTargetsExactly) {
  BodyProportions p;
  pcg32 rng(11, 3);
  for (int trial = 0; trial < 500; ++trial) {
    BodyTargets t = Standing(p);
    t.pelvis_m += Eigen::Vector3d(U(rng, -1, 1), U(rng, -1, 1), U(rng, -0.3, 0.1));
    t.pelvis_yaw_rad = U(rng, -kPi, kPi);
    t.trunk_yaw_rad = t.pelvis_yaw_rad + U(rng, -0.8, 0.8);
    t.trunk_pitch_rad = U(rng, -0.3, 1.0);
    t.trunk_roll_rad = U(rng, -0.5, 0.5);
    // Place every limb target at a random reachable distance from its root.
    const Pose3d trunk = SolvePose(p, t);
    const double arm = p.UpperArm() + p.Forearm(), leg = p.Thigh() + p.Shank();
    const double arm_min = std::abs(p.UpperArm() - p.Forearm()),
                 leg_min = std::abs(p.Thigh() - p.Shank());
    t.left_wrist_m = trunk[CocoIndex(CocoJoint::kLeftShoulder)] +
                     U(rng, arm_min + 0.01, arm * 0.999) * RandomUnit(rng);
    t.right_wrist_m = trunk[CocoIndex(CocoJoint::kRightShoulder)] +
                      U(rng, arm_min + 0.01, arm * 0.999) * RandomUnit(rng);
    t.left_ankle_m = trunk[CocoIndex(CocoJoint::kLeftHip)] +
                     U(rng, leg_min + 0.01, leg * 0.999) * RandomUnit(rng);
    t.right_ankle_m = trunk[CocoIndex(CocoJoint::kRightHip)] +
                      U(rng, leg_min + 0.01, leg * 0.999) * RandomUnit(rng);
    t.left_knee_pole = RandomUnit(rng);
    t.right_knee_pole = RandomUnit(rng);
    t.left_elbow_pole = RandomUnit(rng);
    t.right_elbow_pole = RandomUnit(rng);
    const Pose3d pose = SolvePose(p, t);
    EXPECT_LT((pose[CocoIndex(CocoJoint::kLeftWrist)] - t.left_wrist_m).norm(), 1e-9);
    EXPECT_LT((pose[CocoIndex(CocoJoint::kRightWrist)] - t.right_wrist_m).norm(), 1e-9);
    EXPECT_LT((pose[CocoIndex(CocoJoint::kLeftAnkle)] - t.left_ankle_m).norm(), 1e-9);
    EXPECT_LT((pose[CocoIndex(CocoJoint::kRightAnkle)] - t.right_ankle_m).norm(), 1e-9);
    ExpectBonesExact(p, pose, 1e-9);
    // The knee bends toward its pole: its offset from the hip-ankle line has
    // a non-negative component along the pole.
    const Eigen::Vector3d hip = pose[CocoIndex(CocoJoint::kLeftHip)],
                          ankle = pose[CocoIndex(CocoJoint::kLeftAnkle)];
    const Eigen::Vector3d d = (ankle - hip).normalized();
    const Eigen::Vector3d off = (pose[CocoIndex(CocoJoint::kLeftKnee)] - hip) -
                                (pose[CocoIndex(CocoJoint::kLeftKnee)] - hip).dot(d) * d;
    EXPECT_GE(off.dot(t.left_knee_pole), -1e-9);
  }
}

TEST(Skeleton, SolvePoseClampsUnreachableTargetsAlongTheirDirection) {
  BodyProportions p;
  pcg32 rng(12, 5);
  for (int trial = 0; trial < 200; ++trial) {
    BodyTargets t = Standing(p);
    const Pose3d trunk = SolvePose(p, t);
    const Eigen::Vector3d s = trunk[CocoIndex(CocoJoint::kRightShoulder)];
    const Eigen::Vector3d dir = RandomUnit(rng);
    const double arm = p.UpperArm() + p.Forearm();
    t.right_wrist_m = s + U(rng, 1.01, 5.0) * arm * dir;
    const Eigen::Vector3d h = trunk[CocoIndex(CocoJoint::kLeftHip)];
    const Eigen::Vector3d dir2 = RandomUnit(rng);
    t.left_ankle_m = h + U(rng, 1.01, 5.0) * (p.Thigh() + p.Shank()) * dir2;
    const Pose3d pose = SolvePose(p, t);
    const Eigen::Vector3d w = pose[CocoIndex(CocoJoint::kRightWrist)] - s;
    EXPECT_NEAR(w.norm(), arm, 1e-9);
    EXPECT_GT(w.normalized().dot(dir), 1 - 1e-12);
    const Eigen::Vector3d a = pose[CocoIndex(CocoJoint::kLeftAnkle)] - h;
    EXPECT_NEAR(a.norm(), p.Thigh() + p.Shank(), 1e-9);
    EXPECT_GT(a.normalized().dot(dir2), 1 - 1e-12);
    ExpectBonesExact(p, pose, 1e-9);
  }
  // Too close to the root: the limb folds as far as it can, along the direction.
  BodyTargets t = Standing(p);
  const Eigen::Vector3d s = SolvePose(p, t)[CocoIndex(CocoJoint::kRightShoulder)];
  t.right_wrist_m = s + Eigen::Vector3d(0, 0.01, 0);
  const Pose3d pose = SolvePose(p, t);
  const Eigen::Vector3d w = pose[CocoIndex(CocoJoint::kRightWrist)] - s;
  EXPECT_NEAR(w.norm(), p.UpperArm() - p.Forearm(), 1e-9);
  EXPECT_GT(w.normalized().y(), 1 - 1e-9);
}

TEST(Skeleton, TrunkHipsAndFaceFollowTheAngles) {
  BodyProportions p;
  BodyTargets t = Standing(p);
  t.pelvis_yaw_rad = t.trunk_yaw_rad = kPi;  // facing home (-y)
  Pose3d pose = SolvePose(p, t);
  // Facing -y, the right side is -x.
  EXPECT_LT(pose[CocoIndex(CocoJoint::kRightHip)].x(), pose[CocoIndex(CocoJoint::kLeftHip)].x());
  EXPECT_LT(pose[CocoIndex(CocoJoint::kRightShoulder)].x(),
            pose[CocoIndex(CocoJoint::kLeftShoulder)].x());
  EXPECT_LT(pose[CocoIndex(CocoJoint::kRightEye)].x(), pose[CocoIndex(CocoJoint::kLeftEye)].x());
  // Nose in front of the neck and ears, eyes above the nose.
  EXPECT_LT(pose[CocoIndex(CocoJoint::kNose)].y(), pose[CocoIndex(CocoJoint::kNeck)].y() - 0.05);
  EXPECT_LT(pose[CocoIndex(CocoJoint::kNose)].y(), pose[CocoIndex(CocoJoint::kRightEar)].y());
  EXPECT_GT(pose[CocoIndex(CocoJoint::kRightEye)].z(), pose[CocoIndex(CocoJoint::kNose)].z());
  EXPECT_NEAR((pose[CocoIndex(CocoJoint::kNeck)] - t.pelvis_m).norm(), p.TrunkLength(), 1e-12);
  EXPECT_NEAR(pose[CocoIndex(CocoJoint::kNeck)].z() - t.pelvis_m.z(), p.TrunkLength(), 1e-12);

  // Leaning forward moves the neck toward the facing direction.
  t.trunk_pitch_rad = 0.5;
  pose = SolvePose(p, t);
  EXPECT_NEAR(pose[CocoIndex(CocoJoint::kNeck)].y() - t.pelvis_m.y(),
              -p.TrunkLength() * std::sin(0.5), 1e-12);
  // Positive roll lowers the right shoulder.
  t.trunk_pitch_rad = 0;
  t.trunk_roll_rad = 0.3;
  pose = SolvePose(p, t);
  EXPECT_LT(pose[CocoIndex(CocoJoint::kRightShoulder)].z(),
            pose[CocoIndex(CocoJoint::kLeftShoulder)].z() - 0.05);
  // Head yaw toward the right shoulder turns the nose toward -x here.
  t.trunk_roll_rad = 0;
  t.head_yaw_rad = 1.0;
  pose = SolvePose(p, t);
  EXPECT_LT(pose[CocoIndex(CocoJoint::kNose)].x(), pose[CocoIndex(CocoJoint::kNeck)].x() - 0.05);
  // Head pitch down lowers the nose.
  t.head_yaw_rad = 0;
  const double nose_z = SolvePose(p, t)[CocoIndex(CocoJoint::kNose)].z();
  t.head_pitch_rad = 0.5;
  EXPECT_LT(SolvePose(p, t)[CocoIndex(CocoJoint::kNose)].z(), nose_z - 0.02);
}

TEST(Skeleton, BlendUsesShortestArcForAngles) {
  BodyTargets a, b;
  a.pelvis_yaw_rad = 3.0;
  b.pelvis_yaw_rad = -3.0;  // 0.283 rad away across ±π
  a.pelvis_m = Eigen::Vector3d(0, 0, 1);
  b.pelvis_m = Eigen::Vector3d(2, 0, 1);
  const BodyTargets m = Blend(a, b, 0.5);
  EXPECT_NEAR(std::abs(std::remainder(m.pelvis_yaw_rad, 2 * kPi)), kPi, 1e-12);
  EXPECT_NEAR(m.pelvis_m.x(), 1.0, 1e-12);
  EXPECT_NEAR(Blend(a, b, 0).pelvis_yaw_rad, 3.0, 1e-12);
  EXPECT_NEAR(std::remainder(Blend(a, b, 1).pelvis_yaw_rad - (-3.0), 2 * kPi), 0, 1e-12);
}

TEST(Skeleton, KeyframedBodyHoldsHitsKeysAndIsC1) {
  BodyProportions p;
  BodyTargets k0 = Standing(p), k1 = k0, k2 = k0, k3 = k0;
  k1.pelvis_m.y() += 0.3;
  k1.trunk_yaw_rad = 3.0;
  k2.pelvis_m.y() += 0.5;
  k2.trunk_yaw_rad = -3.0;  // continues across ±π
  k3 = k2;                  // held segment
  k3.right_wrist_m.z() += 0.2;
  KeyframedBody body;
  body.AddKey(1.0, k0);
  body.AddKey(1.4, k1);
  body.AddKey(1.7, k2);
  body.AddKey(2.2, k3);
  EXPECT_DOUBLE_EQ(body.FirstTime(), 1.0);
  EXPECT_DOUBLE_EQ(body.LastTime(), 2.2);
  EXPECT_THROW(body.AddKey(2.2, k3), InputError);
  EXPECT_THROW(body.AddKey(std::nan(""), k3), InputError);
  // Held outside, exact at keys.
  EXPECT_EQ(body.TargetsAt(0.0).pelvis_m, k0.pelvis_m);
  EXPECT_EQ(body.TargetsAt(9.0).right_wrist_m, k3.right_wrist_m);
  EXPECT_NEAR((body.TargetsAt(1.4).pelvis_m - k1.pelvis_m).norm(), 0, 1e-12);
  // Equal values at consecutive keys stay exactly constant in between.
  for (double t = 1.7; t <= 2.2; t += 0.01) {
    EXPECT_NEAR(body.TargetsAt(t).pelvis_m.y(), k2.pelvis_m.y(), 1e-12);
  }
  // Yaw goes the short way (never through 0) and stays within the keys.
  for (double t = 1.4; t <= 1.7; t += 0.005) {
    const double yaw = std::remainder(body.TargetsAt(t).trunk_yaw_rad, 2 * kPi);
    EXPECT_GT(std::abs(yaw), 2.9);
  }
  // C1: one-sided derivatives agree at interior keys; no jumps anywhere.
  for (double key : {1.4, 1.7}) {
    const double h = 1e-6;
    const double left =
        (body.TargetsAt(key).pelvis_m.y() - body.TargetsAt(key - h).pelvis_m.y()) / h;
    const double right =
        (body.TargetsAt(key + h).pelvis_m.y() - body.TargetsAt(key).pelvis_m.y()) / h;
    EXPECT_NEAR(left, right, 1e-3);
  }
  // Poses from the keyframes keep bone lengths.
  for (double t = 0.9; t < 2.3; t += 0.01) ExpectBonesExact(p, body.PoseAt(p, t), 1e-9);
}

TEST(Skeleton, CapsulesSpanTheirJointsAndRadiiMatchJointRadius) {
  BodyProportions p;
  p.height_m = 1.80;
  const Pose3d pose = SolvePose(p, Standing(p));
  const std::vector<BodyCapsule> caps = BodyCapsules(p, pose);
  ASSERT_GE(caps.size(), 14u);
  std::set<int> covered;
  for (const BodyCapsule& c : caps) {
    ASSERT_GE(c.joint_a, 0);
    ASSERT_LT(c.joint_a, kNumCocoJoints);
    ASSERT_GE(c.joint_b, 0);
    ASSERT_LT(c.joint_b, kNumCocoJoints);
    EXPECT_GT(c.radius_m, 0.01);
    EXPECT_LT(c.radius_m, 0.15);
    EXPECT_LE(c.radius_m, JointRadius(p, c.joint_a) + 1e-12);
    EXPECT_LE(c.radius_m, JointRadius(p, c.joint_b) + 1e-12);
    covered.insert(c.joint_a);
    covered.insert(c.joint_b);
  }
  // Every body joint except the face points is tagged by some capsule; all
  // joints have a radius.
  for (int j = 0; j < kNumCocoJoints; ++j) EXPECT_GT(JointRadius(p, j), 0) << j;
  for (CocoJoint j : {CocoJoint::kNeck, CocoJoint::kRightWrist, CocoJoint::kLeftAnkle,
                      CocoJoint::kRightKnee, CocoJoint::kLeftShoulder, CocoJoint::kNose}) {
    EXPECT_TRUE(covered.count(CocoIndex(j))) << CocoIndex(j);
  }
  EXPECT_EQ(JointRadius(p, -1), 0);
  EXPECT_EQ(JointRadius(p, kNumCocoJoints), 0);
  // Limb capsules end at the joints they name; feet reach down to the sole.
  double lowest = 1e9;
  for (const BodyCapsule& c : caps) {
    if (c.joint_a != c.joint_b && c.joint_a != CocoIndex(CocoJoint::kNeck)) {
      EXPECT_LT((c.a_m - pose[c.joint_a]).norm(), 1e-12);
      EXPECT_LT((c.b_m - pose[c.joint_b]).norm(), 1e-12);
    }
    lowest = std::min({lowest, c.a_m.z() - c.radius_m, c.b_m.z() - c.radius_m});
  }
  EXPECT_NEAR(lowest, 0.0, 1e-9);  // standing on z = 0
  // The head sphere encloses the face points.
  for (const BodyCapsule& c : caps) {
    if (c.joint_a == CocoIndex(CocoJoint::kNose) && c.joint_b == CocoIndex(CocoJoint::kNose)) {
      for (CocoJoint f : {CocoJoint::kNose, CocoJoint::kRightEye, CocoJoint::kLeftEar}) {
        EXPECT_LT((pose[CocoIndex(f)] - c.a_m).norm(), c.radius_m + 0.01);
      }
    }
  }
  // Scaling the body scales the radii.
  BodyProportions q;
  q.height_m = 2.16;
  EXPECT_NEAR(JointRadius(q, CocoIndex(CocoJoint::kRightKnee)) /
                  JointRadius(p, CocoIndex(CocoJoint::kRightKnee)),
              1.2, 1e-12);
}

}  // namespace
}  // namespace lego
