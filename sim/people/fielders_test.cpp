#include "sim/people/fielders.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "tests/support/coco_bones.h"
#include "tracker/core/input_error.h"

namespace lego {
namespace {

using test::RigidCocoBones;

// Checks bone lengths, planted feet and joint speeds over [t0, t1] at 1 ms.
template <typename Motion>
void ExpectRigidPlantedAndCalm(const Motion& m, double t0, double t1, double max_speed) {
  const Pose3d ref = m.PoseAt(t0);
  Pose3d prev = ref;
  for (double t = t0 + 1e-3; t < t1; t += 1e-3) {
    const Pose3d p = m.PoseAt(t);
    for (const auto& [a, b] : RigidCocoBones()) {
      ASSERT_NEAR((p[CocoIndex(a)] - p[CocoIndex(b)]).norm(),
                  (ref[CocoIndex(a)] - ref[CocoIndex(b)]).norm(), 1e-6)
          << t;
    }
    for (CocoJoint a : {CocoJoint::kLeftAnkle, CocoJoint::kRightAnkle}) {
      ASSERT_LT((p[CocoIndex(a)] - ref[CocoIndex(a)]).norm(), 1e-3) << "foot moved at t=" << t;
    }
    for (int j = 0; j < kNumCocoJoints; ++j) {
      ASSERT_LT((p[j] - prev[j]).norm() / 1e-3, max_speed) << "joint " << j << " t=" << t;
    }
    prev = p;
  }
}

TEST(CatcherMotion, CrouchesBehindThePlateFacingThePitcher) {
  const CatcherMotion c(1.85, Eigen::Vector3d(0.1, CatcherMotion::kGlovePlaneYM, 0.7), 2.0,
                        Hand::kLeft, 3);
  const Pose3d p = c.PoseAt(0.5);
  const Eigen::Vector3d hips =
      0.5 * (p[CocoIndex(CocoJoint::kLeftHip)] + p[CocoIndex(CocoJoint::kRightHip)]);
  EXPECT_NEAR(hips.z(), 0.55, 0.05);
  EXPECT_GE(hips.y(), -1.0);
  EXPECT_LE(hips.y(), -0.9);
  EXPECT_LT(std::abs(hips.x()), 0.1);
  // Facing +y: his right is +x; the nose is toward the pitcher.
  EXPECT_GT(p[CocoIndex(CocoJoint::kRightHip)].x(), p[CocoIndex(CocoJoint::kLeftHip)].x());
  EXPECT_GT(p[CocoIndex(CocoJoint::kNose)].y(), p[CocoIndex(CocoJoint::kNeck)].y());
  // Knees forward of the hips and well above the ankles (a crouch).
  EXPECT_GT(p[CocoIndex(CocoJoint::kLeftKnee)].y(), hips.y() + 0.15);
  EXPECT_GT(p[CocoIndex(CocoJoint::kLeftKnee)].z(), hips.z() - 0.1);
  // The whole body is behind the plate's rear point and below 1.3 m.
  for (int j = 0; j < kNumCocoJoints; ++j) {
    EXPECT_LT(p[j].y(), 0.0) << j;
    EXPECT_LT(p[j].z(), 1.3) << j;
  }
}

TEST(CatcherMotion, GloveArrivesAtTheCatchPointOnTime) {
  const double catch_time = 1.7;
  for (const Hand glove : {Hand::kLeft, Hand::kRight}) {
    for (const Eigen::Vector3d& target :
         {Eigen::Vector3d(0.0, -0.45, 0.75), Eigen::Vector3d(-0.25, -0.45, 0.45),
          Eigen::Vector3d(0.3, -0.5, 1.05), Eigen::Vector3d(0.15, -0.40, 0.30)}) {
      const CatcherMotion c(1.83, target, catch_time, glove, 11);
      EXPECT_LT((c.GloveAt(catch_time) - target).norm(), 0.01) << target.transpose();
      // Well before the pitch the glove is at its resting target, and it
      // moves continuously.
      EXPECT_LT((c.GloveAt(catch_time - 0.5) - c.RestingGlove()).norm(), 0.01);
      Eigen::Vector3d prev = c.GloveAt(catch_time - 0.6);
      for (double t = catch_time - 0.6; t < catch_time + 0.5; t += 1e-3) {
        const Eigen::Vector3d g = c.GloveAt(t);
        ASSERT_LT((g - prev).norm(), 0.01) << t;  // < 10 m/s
        prev = g;
      }
      // The glove is on the gloved hand.
      const Pose3d p = c.PoseAt(catch_time);
      const int wrist =
          CocoIndex(glove == Hand::kLeft ? CocoJoint::kLeftWrist : CocoJoint::kRightWrist);
      EXPECT_NEAR((c.GloveAt(catch_time) - p[wrist]).norm(), c.GloveHoldDistance(), 1e-9);
    }
  }
}

TEST(CatcherMotion, BonesConstantFeetPlantedAndCalm) {
  const CatcherMotion c(1.90, Eigen::Vector3d(-0.2, -0.45, 0.9), 1.2, Hand::kLeft, 8);
  ExpectRigidPlantedAndCalm(c, 0.0, 2.5, 8.0);
}

TEST(CatcherMotion, RejectsBadInput) {
  EXPECT_THROW(CatcherMotion(1.0, Eigen::Vector3d(0, -0.45, 0.7), 1, Hand::kLeft, 1), InputError);
  EXPECT_THROW(CatcherMotion(1.8, Eigen::Vector3d(0, std::nan(""), 0.7), 1, Hand::kLeft, 1),
               InputError);
}

TEST(UmpireMotion, SetsBehindTheCatcherInTheSlot) {
  for (const bool rhb : {true, false}) {
    const UmpireMotion u(1.85, rhb, 2.0, 4);
    const Pose3d stand = u.PoseAt(0.5), set = u.PoseAt(2.0);
    auto hips = [](const Pose3d& p) {
      return Eigen::Vector3d(
          0.5 * (p[CocoIndex(CocoJoint::kLeftHip)] + p[CocoIndex(CocoJoint::kRightHip)]));
    };
    EXPECT_NEAR(hips(stand).y(), -1.8, 0.1);
    EXPECT_NEAR(hips(set).y(), -1.8, 0.15);
    // In the slot on the batter's side of the catcher.
    EXPECT_LT(rhb ? hips(set).x() : -hips(set).x(), -0.15);
    // Dropped: hips at least 15 cm lower, trunk leaning, hands on the knees.
    EXPECT_LT(hips(set).z(), hips(stand).z() - 0.15);
    EXPECT_GT(set[CocoIndex(CocoJoint::kNeck)].y(), hips(set).y() + 0.2);
    EXPECT_LT((set[CocoIndex(CocoJoint::kLeftWrist)] - set[CocoIndex(CocoJoint::kLeftKnee)]).norm(),
              0.15);
    EXPECT_LT(
        (set[CocoIndex(CocoJoint::kRightWrist)] - set[CocoIndex(CocoJoint::kRightKnee)]).norm(),
        0.15);
    // Head above the catcher's (the catcher's head is below 1.2 m).
    EXPECT_GT(set[CocoIndex(CocoJoint::kNose)].z(), 1.2);
    EXPECT_LT(u.SetStartTime(), u.SetTime());
    // Slight sway while set.
    double moved = 0;
    for (double t = 2.0; t < 3.4; t += 0.05) {
      moved = std::max(
          moved,
          (u.PoseAt(t)[CocoIndex(CocoJoint::kNeck)] - set[CocoIndex(CocoJoint::kNeck)]).norm());
    }
    EXPECT_GT(moved, 0.002);
    EXPECT_LT(moved, 0.05);
  }
}

TEST(UmpireMotion, BonesConstantFeetPlantedAndCalm) {
  const UmpireMotion u(1.78, true, 1.0, 9);
  ExpectRigidPlantedAndCalm(u, 0.0, 4.0, 5.0);
  EXPECT_THROW(UmpireMotion(3.0, true, 1.0, 1), InputError);
}

}  // namespace
}  // namespace lego
