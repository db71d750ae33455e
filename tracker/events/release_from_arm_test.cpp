#include "tracker/events/release_from_arm.h"

#include <gtest/gtest.h>

#include <cmath>
#include <pcg_random.hpp>
#include <string>

#include "tracker/core/input_error.h"

namespace lego {
namespace {

constexpr int kRWrist = BodyJointSlot(CocoJoint::kRightWrist);
constexpr int kLWrist = BodyJointSlot(CocoJoint::kLeftWrist);

// Wrist travel: `amplitude` px along a 30 deg direction following a normal
// CDF in time, so its speed is a Gaussian of width sigma frames peaking at
// `peak_frame`: amplitude / (sigma sqrt(2 pi)) px per frame at the peak.
Eigen::Vector2d Travel(double t, double amplitude, double peak_frame, double sigma) {
  const double s = amplitude * 0.5 * (1 + std::erf((t - peak_frame) / (sigma * std::sqrt(2.0))));
  return Eigen::Vector2d(600, 200) + s * Eigen::Vector2d(std::cos(0.5236), std::sin(0.5236));
}

// 120 frames at 30 fps: the throwing wrist travels 400 px peaking at 60.3,
// the glove wrist 100 px peaking at 52, each elbow 42.4 px from its wrist
// (threshold 10 forearms/s = 424 px/s); other joints still; +-0.05 px of
// seeded noise on every joint.
BodyJointSeries Pitcher(BodySide throwing) {
  BodyJointSeries s;
  s.fps = 30;
  s.first_frame = 0;
  pcg32 rng(5, 9);
  auto noise = [&] { return 0.1 * (rng() / 4294967296.0 - 0.5); };
  const int throw_slot = throwing == BodySide::kRight ? kRWrist : kLWrist;
  const int glove_slot = throwing == BodySide::kRight ? kLWrist : kRWrist;
  for (int t = 0; t < 120; ++t) {
    std::array<Eigen::Vector2d, 12> px;
    for (int j = 0; j < 12; ++j) px[j] = Eigen::Vector2d(500 + 10 * j, 300);
    px[throw_slot] = Travel(t, 400, 60.3, 2.5);
    px[glove_slot] = Travel(t, 100, 52, 2.5);
    px[BodyJointSlot(CocoJoint::kRightElbow)] = px[kRWrist] + Eigen::Vector2d(-30, 30);
    px[BodyJointSlot(CocoJoint::kLeftElbow)] = px[kLWrist] + Eigen::Vector2d(-30, 30);
    for (auto& p : px) p += Eigen::Vector2d(noise(), noise());
    s.px.push_back(px);
    std::array<bool, 12> ok;
    ok.fill(true);
    s.valid.push_back(ok);
  }
  return s;
}

// The continuous peak speed of the throwing wrist, px/s: the central
// difference over +-1 frame can only be lower (it averages the speed).
const double kPeakSpeed = 400 / (2.5 * std::sqrt(2 * std::acos(-1.0))) * 30;

TEST(ReleaseFromArmOptions, BadFieldsAreNamed) {
  EXPECT_NO_THROW(ReleaseFromArmOptions().Check());
  auto expect_field = [](ReleaseFromArmOptions o, const std::string& field) {
    try {
      o.Check();
      ADD_FAILURE() << "no throw for " << field;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  ReleaseFromArmOptions o;
  o.reliability_half_window = 0;
  expect_field(o, "reliability_half_window");
  o = {};
  o.min_found_fraction = 0;
  expect_field(o, "min_found_fraction");
  o.min_found_fraction = 1.5;
  expect_field(o, "min_found_fraction");
  o = {};
  o.min_peak_speed_forearms_per_s = -1;
  expect_field(o, "min_peak_speed_forearms_per_s");
  o = {};
  o.reference_fps = 0;
  expect_field(o, "reference_fps");
  EXPECT_THROW(EstimateReleaseFromArm(Pitcher(BodySide::kRight), o), InputError);
}

TEST(ReleaseFromArm, FastestWristGivesReleaseAndArm) {
  for (BodySide side : {BodySide::kRight, BodySide::kLeft}) {
    SCOPED_TRACE(side == BodySide::kRight ? "right" : "left");
    const ReleaseFromArm r = EstimateReleaseFromArm(Pitcher(side), {});
    ASSERT_TRUE(r.throwing_arm && r.release_frame && r.release_frame_refined);
    EXPECT_EQ(*r.throwing_arm, side);
    EXPECT_EQ(*r.release_frame, 60);  // nearest frame to 60.3
    EXPECT_NEAR(*r.release_frame_refined, 60.3, 0.05);
    const auto& thrower = r.wrists[side == BodySide::kRight ? 0 : 1];
    const auto& glove = r.wrists[side == BodySide::kRight ? 1 : 0];
    ASSERT_TRUE(thrower && glove);
    EXPECT_LE(thrower->speed_px_per_s, kPeakSpeed);
    EXPECT_GE(thrower->speed_px_per_s, 0.9 * kPeakSpeed);
    EXPECT_EQ(glove->frame, 52);
    EXPECT_NEAR(glove->speed_px_per_s, kPeakSpeed / 4, 0.1 * kPeakSpeed / 4);
    EXPECT_DOUBLE_EQ(thrower->found_fraction, 1);
  }
}

TEST(ReleaseFromArm, OneLostSampleAtThePeakIsStillReliable) {
  BodyJointSeries s = Pitcher(BodySide::kRight);
  s.valid[60][kRWrist] = false;  // the speed at 60 needs only 59 and 61
  const ReleaseFromArm r = EstimateReleaseFromArm(s, {});
  ASSERT_TRUE(r.release_frame);
  EXPECT_EQ(*r.release_frame, 60);
  EXPECT_DOUBLE_EQ(r.wrists[0]->found_fraction, 6.0 / 7);
  // 59 and 61 have no speed (they need 60): no parabola, refined = frame.
  EXPECT_DOUBLE_EQ(*r.release_frame_refined, 60);
}

TEST(ReleaseFromArm, GapAtThePeakIsUnreliable) {
  BodyJointSeries s = Pitcher(BodySide::kRight);
  for (int t : {59, 60, 61}) s.valid[t][kRWrist] = false;
  const ReleaseFromArm r = EstimateReleaseFromArm(s, {});
  // The right wrist's measurable peak (frame 57 or 63) has 2 of its 7
  // samples missing, and it is still the faster wrist: no answer.
  ASSERT_TRUE(r.wrists[0]);
  EXPECT_FALSE(r.wrists[0]->reliable);
  EXPECT_LT(r.wrists[0]->found_fraction, 0.8);
  EXPECT_FALSE(r.release_frame);
  EXPECT_FALSE(r.throwing_arm);
  // Accepting 5 of 7 gives the measurable peak, which is next to the gap.
  ReleaseFromArmOptions lax;
  lax.min_found_fraction = 0.7;
  const ReleaseFromArm l = EstimateReleaseFromArm(s, lax);
  ASSERT_TRUE(l.release_frame);
  EXPECT_TRUE(*l.release_frame == 57 || *l.release_frame == 63) << *l.release_frame;
}

TEST(ReleaseFromArm, StillArmsOrACutAccelerationAreUnreliable) {
  const BodyJointSeries s = Pitcher(BodySide::kRight);
  // Frames 0..40: both wrists still (speeds of jitter, ~0.1 px/frame, far
  // under 424 px/s), so the fastest frame is noise.
  ReleaseFromArm r = EstimateReleaseFromArm(s, {}, 0, 40);
  ASSERT_TRUE(r.wrists[0]);
  EXPECT_NEAR(r.wrists[0]->forearm_px, std::hypot(30, 30), 0.2);
  EXPECT_LT(r.wrists[0]->speed_px_per_s, 10);
  EXPECT_FALSE(r.release_frame);
  // Without the speed check that noise would pass as a release.
  ReleaseFromArmOptions any_speed;
  any_speed.min_peak_speed_forearms_per_s = 0;
  EXPECT_TRUE(EstimateReleaseFromArm(s, any_speed, 0, 40).release_frame);
  // Frames 0..58: the throw is cut while the wrist still accelerates; the
  // frame just past the range is faster, so it is no peak.
  r = EstimateReleaseFromArm(s, {}, 0, 58);
  ASSERT_TRUE(r.wrists[0]);
  EXPECT_EQ(r.wrists[0]->frame, 58);
  EXPECT_FALSE(r.wrists[0]->reliable);
  EXPECT_FALSE(r.release_frame);
  // A range around the throw finds it.
  r = EstimateReleaseFromArm(s, {}, 55, 70);
  EXPECT_EQ(r.release_frame, 60);
  // A range past the end of the series finds nothing.
  r = EstimateReleaseFromArm(s, {}, 200, 300);
  EXPECT_FALSE(r.wrists[0]);
  EXPECT_FALSE(r.release_frame);
}

}  // namespace
}  // namespace lego
