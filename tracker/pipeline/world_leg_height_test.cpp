#include "tracker/pipeline/world_leg_height.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tracker/core/input_error.h"
#include "tracker/core/units.h"
#include "tracker/events/batter_events.h"

namespace lego {
namespace {

constexpr int kLKnee = BodyJointSlot(CocoJoint::kLeftKnee);
constexpr int kRKnee = BodyJointSlot(CocoJoint::kRightKnee);
constexpr int kLAnkle = BodyJointSlot(CocoJoint::kLeftAnkle);
constexpr int kRAnkle = BodyJointSlot(CocoJoint::kRightAnkle);

// A batter's knees and ankles over 80 frames at 30 fps: the right leg stands;
// the left (lead) leg lifts straight up by 0.25 m (ankle) and 0.15 m (knee),
// peak at frame 40 (frames 30-40 up, sin^2), then strides 0.6 m toward the
// mound (+y) and back down to the ground over frames 40-50, and stays.
Eigen::Vector3d LegJoint(int slot, int frame) {
  const double up = frame < 30    ? 0
                    : frame <= 40 ? std::pow(std::sin(kPi / 2 * (frame - 30) / 10.0), 2)
                    : frame <= 50 ? std::pow(std::cos(kPi / 2 * (frame - 40) / 10.0), 2)
                                  : 0;
  const double forward = frame <= 40   ? 0
                         : frame <= 50 ? 0.6 * std::pow(std::sin(kPi / 2 * (frame - 40) / 10.0), 2)
                                       : 0.6;
  switch (slot) {
    case kRAnkle:
      return {-0.8, -0.2, 0.08};
    case kRKnee:
      return {-0.8, -0.2, 0.5};
    case kLAnkle:
      return {-0.8, 0.2 + forward, 0.08 + 0.25 * up};
    default:  // left knee
      return {-0.8, 0.2 + forward, 0.5 + 0.15 * up};
  }
}

JointTrajectory Project(const Camera& cam, int frames) {
  JointTrajectory j;
  j.fps = cam.fps;
  j.first_frame = 0;
  for (int f = 0; f < frames; ++f) {
    std::array<Eigen::Vector2d, 12> px;
    px.fill(Eigen::Vector2d::Zero());
    std::array<bool, 12> valid{};
    for (int slot : {kLKnee, kRKnee, kLAnkle, kRAnkle}) {
      px[slot] = *cam.ProjectToPixel(LegJoint(slot, f));
      valid[slot] = true;
    }
    j.px.push_back(px);
    j.valid.push_back(valid);
  }
  return j;
}

Camera Block(const std::string& name, const Eigen::Vector3d& at, const Eigen::Vector3d& look) {
  Camera c = Camera::LookAt(name, at, look, 960, 540, 32);
  c.fps = 30;
  c.shutter_s = 0.002;
  return c;
}

TEST(WorldLegHeight, TriangulatedHeightIsTheTrueHeightAndFindsTheLift) {
  const Camera home = Block("home", {0.6, -22, 13}, {0, 6.5, 0.2});
  const Camera first = Block("first", {23, 8.5, 9.5}, {0, 8.4, 0.9});
  const JointTrajectory jh = Project(home, 80), jf = Project(first, 80);
  const std::vector<PlayerView> views = {{&home, &jh}, {&first, &jf}};
  const auto series = WorldLegHeightSeries(views, 0);
  ASSERT_TRUE(series);
  for (int f = 0; f + 1 < 80; ++f) {
    for (int slot : {kLKnee, kRKnee, kLAnkle, kRAnkle}) {
      ASSERT_TRUE(series->valid[f][slot]) << f;
      EXPECT_NEAR(series->px[f][slot].y(), -1000 * LegJoint(slot, f).z(), 1e-3) << f;
    }
  }
  // The leg lift from the world heights is the true peak, frame 40 (release
  // at 50: window [30, 57] without a first step, capped at r + 7).
  const BatterEventsOptions options;
  const auto world = DetectBatterLegLift(*series, 50, std::nullopt, options);
  ASSERT_TRUE(world);
  EXPECT_EQ(world->leg_lift_frame, 40);
  EXPECT_EQ(world->foot_down_frame, 50);
  BatterEventsOptions higher;
  higher.leg_height = LegHeight::kHigherLeg;  // the lifted (left) leg alone
  const auto lifted = DetectBatterLegLift(*series, 50, std::nullopt, higher);
  ASSERT_TRUE(lifted);
  EXPECT_EQ(lifted->leg_lift_frame, 40);
  EXPECT_EQ(lifted->foot_down_frame, 50);
  // Image y from behind the plate takes the stride for the lift: the
  // highest image point is where the foot is farthest toward the mound.
  BodyJointSeries image;
  image.fps = 30;
  image.px = jh.px;
  image.valid = jh.valid;
  const auto from_image = DetectBatterLegLift(image, 50, std::nullopt, options);
  ASSERT_TRUE(from_image);
  EXPECT_GE(from_image->leg_lift_frame, 45);
}

TEST(WorldLegHeight, NeedsASecondCalibratedViewAtAnAngle) {
  const Camera home = Block("home", {0.6, -22, 13}, {0, 6.5, 0.2});
  const JointTrajectory jh = Project(home, 80);
  EXPECT_FALSE(WorldLegHeightSeries({{&home, &jh}}, 0));
  EXPECT_FALSE(WorldLegHeightSeries({{&home, &jh}, {nullptr, &jh}}, 0));
  // A second block 0.5 m beside the first sees the leg along nearly the
  // same rays (about 1.2 deg apart, below the 5 deg minimum).
  const Camera twin = Block("twin", {1.1, -22, 13}, {0, 6.5, 0.2});
  const JointTrajectory jt = Project(twin, 80);
  EXPECT_FALSE(WorldLegHeightSeries({{&home, &jh}, {&twin, &jt}}, 0));
  EXPECT_THROW(WorldLegHeightSeries({{&home, &jh}}, 3), InputError);
  WorldLegHeightOptions bad;
  bad.min_valid_share = 0;
  EXPECT_THROW(bad.Check(), InputError);
}

}  // namespace
}  // namespace lego
