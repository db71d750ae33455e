#include "tracker/events/batter_events.h"

#include <gtest/gtest.h>

#include <cmath>
#include <pcg_random.hpp>
#include <string>

#include "tracker/core/input_error.h"
#include "tracker/core/units.h"

namespace lego {
namespace {

constexpr int kLKnee = BodyJointSlot(CocoJoint::kLeftKnee);
constexpr int kLAnkle = BodyJointSlot(CocoJoint::kLeftAnkle);
constexpr int kRKnee = BodyJointSlot(CocoJoint::kRightKnee);
constexpr int kRAnkle = BodyJointSlot(CocoJoint::kRightAnkle);

// The paper's gradient method (the default is the displacement onset).
BatterEventsOptions Gradient() {
  BatterEventsOptions o;
  o.first_step_method = FirstStepMethod::kGradientThreshold;
  return o;
}

// A play of the batter, frame counts given at 30 fps and stretched by c =
// fps / 30:
//  * standing, knees at y 300 and ankles at y 380 (rest leg height 340);
//  * left leg lifted over [72c, 88c]: knee and ankle up by 30 and 40 px times
//    sin^2, so the leg is highest at 80c and back at rest from 88c on;
//  * swing: wrists and elbows (4 of 12 joints) sweep 80 px in x over
//    [95c, 110c], against the run direction;
//  * first step at 120c: every joint moves `speed_30` px per 30 fps frame
//    along `dir` (x) from then on, so the central x-gradient is speed/2 at 120c
//    and speed from 120c + 1 on;
//  * uniform x noise of +-0.05 px (seeded).
BodyJointSeries Batter(double fps, int dir, double speed_30, uint64_t seed = 1) {
  const double c = fps / 30;
  const int frames = static_cast<int>(std::lround(150 * c));
  pcg32 rng(seed, 11);
  auto noise = [&] { return 0.1 * (rng() / 4294967296.0 - 0.5); };
  const double base_x[12] = {380, 370, 380, 420, 430, 420, 390, 390, 390, 410, 410, 410};
  const double base_y[12] = {100, 150, 190, 100, 150, 190, 200, 300, 380, 200, 300, 380};
  BodyJointSeries s;
  s.fps = fps;
  for (int t = 0; t < frames; ++t) {
    std::array<Eigen::Vector2d, 12> px;
    double lift = 0;
    if (t >= 72 * c && t <= 88 * c) {
      const double u = std::sin(kPi * (t - 72 * c) / (16 * c));
      lift = u * u;
    }
    double swing = 0;
    if (t >= 95 * c && t <= 110 * c) swing = -dir * 80 * std::sin(kPi * (t - 95 * c) / (15 * c));
    const double run = t >= 120 * c ? dir * (speed_30 / c) * (t - 120 * c) : 0;
    for (int j = 0; j < 12; ++j) {
      double x = base_x[j] + run + noise(), y = base_y[j];
      if (j == kLKnee) y -= 30 * lift;
      if (j == kLAnkle) y -= 40 * lift;
      const CocoJoint cj = kBodyJoints[j];
      if (cj == CocoJoint::kRightWrist || cj == CocoJoint::kLeftWrist ||
          cj == CocoJoint::kRightElbow || cj == CocoJoint::kLeftElbow) {
        x += swing;
      }
      px[j] = {x, y};
    }
    s.px.push_back(px);
    std::array<bool, 12> ok;
    ok.fill(true);
    s.valid.push_back(ok);
  }
  return s;
}

TEST(BatterEventsOptions, DefaultsAreThePapersAndBadFieldsAreNamed) {
  const BatterEventsOptions d;
  EXPECT_NO_THROW(d.Check());
  EXPECT_EQ(d.gradient_threshold_px, 4);
  EXPECT_EQ(d.leg_lift_before_release, 20);
  EXPECT_EQ(d.leg_lift_before_first_step, 10);
  EXPECT_EQ(d.foot_down_range, 10);
  auto expect_field = [](BatterEventsOptions o, const std::string& field) {
    try {
      o.Check();
      ADD_FAILURE() << "no throw for " << field;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  BatterEventsOptions o;
  o.gradient_threshold_px = 0;
  expect_field(o, "gradient_threshold_px");
  o = {};
  o.threshold_step_px = -1;
  expect_field(o, "threshold_step_px");
  o = {};
  o.min_gradient_threshold_px = 5;
  expect_field(o, "min_gradient_threshold_px");
  o = {};
  o.min_run_frames = 0;
  expect_field(o, "min_run_frames");
  o = {};
  o.leave_body_heights = 0;
  expect_field(o, "leave_body_heights");
  o = {};
  o.onset_window = 1;
  expect_field(o, "onset_window");
  o = {};
  o.gradient_joints = {3, 12};
  expect_field(o, "gradient_joints");
  o = {};
  o.first_step_after_release_max = 5;
  expect_field(o, "first_step_after_release_max");
  o = {};
  o.foot_down_range = 0;
  expect_field(o, "foot_down_range");
  o = {};
  o.rest_before_lift = -1;
  expect_field(o, "rest_before_lift");
  o = {};
  o.reference_fps = -30;
  expect_field(o, "reference_fps");
  EXPECT_THROW(DetectBatterEvents(Batter(30, 1, 6), 90, o), InputError);
}

TEST(BatterFirstStep, HandWorkedGradient) {
  // Every joint at x = 0, 0, 10, 20, 30: gradients 0 (one-sided), 5, 10, 10,
  // 10 (one-sided); 5 > 4 starts the first two-frame run, at index 1.
  BodyJointSeries s;
  s.fps = 30;
  s.first_frame = 7;
  for (double x : {0.0, 0.0, 10.0, 20.0, 30.0}) {
    std::array<Eigen::Vector2d, 12> px;
    px.fill(Eigen::Vector2d(x, 0));
    s.px.push_back(px);
    std::array<bool, 12> ok;
    ok.fill(true);
    s.valid.push_back(ok);
  }
  auto step = DetectBatterFirstStep(s, std::nullopt, Gradient());
  ASSERT_TRUE(step);
  EXPECT_EQ(step->frame, 8);
  EXPECT_EQ(step->direction, 1);
  EXPECT_DOUBLE_EQ(step->threshold_px_per_frame, 4);
  BatterEventsOptions left = Gradient();
  left.run_direction = RunDirection::kNegativeX;
  EXPECT_FALSE(DetectBatterFirstStep(s, std::nullopt, left));
  // Half the joints lost at index 1 still leaves a median (6 of 12 needed);
  // seven lost does not, so the run starts at index 2.
  for (int j = 0; j < 6; ++j) s.valid[0][j] = s.valid[2][j] = false;
  EXPECT_EQ(DetectBatterFirstStep(s, std::nullopt, Gradient())->frame, 8);
  s.valid[0][6] = s.valid[2][6] = false;
  EXPECT_EQ(DetectBatterFirstStep(s, std::nullopt, Gradient())->frame, 9);
}

TEST(BatterFirstStep, BothSidesAndEveryDirectionRule) {
  for (int dir : {1, -1}) {
    SCOPED_TRACE(dir);
    const BodyJointSeries s = Batter(30, dir, 6);
    BatterEventsOptions o = Gradient();
    for (RunDirection rule : {RunDirection::kEither, RunDirection::kInfer,
                              dir > 0 ? RunDirection::kPositiveX : RunDirection::kNegativeX}) {
      o.run_direction = rule;
      // Gradient 3 at frame 120, 6 from 121 on: 121 is the first over 4.
      for (std::optional<int> release : {std::optional<int>(90), std::optional<int>()}) {
        const auto step = DetectBatterFirstStep(s, release, o);
        ASSERT_TRUE(step);
        EXPECT_EQ(step->frame, 121);
        EXPECT_EQ(step->direction, dir);
        EXPECT_DOUBLE_EQ(step->threshold_px_per_frame, 4);
      }
    }
    // Thresholding the wrong way finds nothing: the swing moves only 4 of the
    // 12 joints, which the median ignores.
    o.run_direction = dir > 0 ? RunDirection::kNegativeX : RunDirection::kPositiveX;
    EXPECT_FALSE(DetectBatterFirstStep(s, 90, o));
  }
}

TEST(BatterFirstStep, LowersTheThresholdUntilFound) {
  // 3 px/frame: levels 4, 3.7, 3.4, 3.1 find nothing, 2.8 finds frame 121
  // (frame 120's gradient is 1.5).
  const auto slow = DetectBatterFirstStep(Batter(30, -1, 3), 90, Gradient());
  ASSERT_TRUE(slow);
  EXPECT_EQ(slow->frame, 121);
  EXPECT_NEAR(slow->threshold_px_per_frame, 2.8, 1e-9);
  // 0.25 px/frame (plus at most 0.05 of noise) stays under the last level,
  // 4 - 12 * 0.3 = 0.4.
  EXPECT_FALSE(DetectBatterFirstStep(Batter(30, 1, 0.25), 90, {}));
  // A release window that ends before the run finds nothing either.
  EXPECT_FALSE(DetectBatterFirstStep(Batter(30, 1, 6), 60, {}));
}

TEST(BatterFirstStep, ScalesWithFrameRate) {
  // At 60 fps: 3 px per frame, threshold 4 * 30 / 60 = 2, two-frame run -> 4
  // frames; gradient 1.5 at frame 240, 3 from 241 on.
  const auto step = DetectBatterFirstStep(Batter(60, 1, 6), 180, Gradient());
  ASSERT_TRUE(step);
  EXPECT_EQ(step->frame, 241);
  EXPECT_DOUBLE_EQ(step->threshold_px_per_frame, 2);
}

// Batter(fps, dir, 0) (stance, leg lift, swing, no run) with an accelerating
// run from 120c on: every joint's x moves dir * accel_30 * ((t - 120c) / c)^2,
// i.e. from rest with constant acceleration (2 accel_30 px per 30 fps frame^2).
BodyJointSeries AcceleratingBatter(double fps, int dir, double accel_30, uint64_t seed = 1) {
  BodyJointSeries s = Batter(fps, dir, 0, seed);
  const double c = fps / 30;
  for (size_t t = 0; t < s.px.size(); ++t) {
    const double tau = std::max(0.0, (static_cast<double>(t) - 120 * c) / c);
    for (int j = 0; j < 12; ++j) s.px[t][j].x() += dir * accel_30 * tau * tau;
  }
  return s;
}

TEST(FitRestThenAccelerationOnset, RecoversAPlantedOnset) {
  // x = 5 before frame 31, 5 + 0.3 (t - 31)^2 from then on; frames 20..50.
  std::vector<double> x;
  std::vector<bool> valid;
  for (int t = 20; t <= 50; ++t) {
    x.push_back(5 + (t > 31 ? 0.3 * (t - 31) * (t - 31) : 0.0));
    valid.push_back(t != 33);  // a lost sample changes nothing
  }
  EXPECT_EQ(FitRestThenAccelerationOnset(x, valid, 20, 1, 20, 49), std::optional<int>(31));
  // Mirrored, and asked for the mirrored direction.
  for (double& v : x) v = -v;
  EXPECT_EQ(FitRestThenAccelerationOnset(x, valid, 20, -1, 20, 49), std::optional<int>(31));
  // The wrong direction: no onset with a > 0 along it.
  EXPECT_FALSE(FitRestThenAccelerationOnset(x, valid, 20, 1, 20, 49));
  // Too few samples.
  EXPECT_FALSE(FitRestThenAccelerationOnset({1, 2}, {true, true}, 0, 1, 0, 1));
}

TEST(BatterFirstStep, DisplacementOnsetFindsTheStartOfAnAcceleratingRun) {
  // Body height: joints from y 100 to 380, 280 px; leave 0.3 * 280 = 84 px.
  for (double fps : {30.0, 120.0}) {
    for (int dir : {1, -1}) {
      SCOPED_TRACE(std::to_string(fps) + " fps, dir " + std::to_string(dir));
      const BodyJointSeries s = AcceleratingBatter(fps, dir, 2);
      EXPECT_DOUBLE_EQ(BatterBodyHeightPx(s), 280);
      const int onset = static_cast<int>(std::lround(120 * fps / 30));
      for (std::optional<int> release : {std::optional<int>(90 * fps / 30), std::optional<int>()}) {
        const auto step = DetectBatterFirstStep(s, release, {});
        ASSERT_TRUE(step);
        // The speed threshold of the paper's method fires later: at 30 fps
        // the gradient first exceeds 4 px/frame at frame 121 + 1.
        EXPECT_EQ(step->frame, onset);
        EXPECT_EQ(step->direction, dir);
      }
      const auto paper = DetectBatterFirstStep(s, std::nullopt, Gradient());
      ASSERT_TRUE(paper);
      EXPECT_GT(paper->frame, onset);
    }
  }
}

TEST(BatterFirstStep, DisplacementOnsetIsIndependentOfImageScale) {
  BodyJointSeries s = AcceleratingBatter(120, 1, 2);
  for (auto& frame : s.px) {
    for (auto& p : frame) p *= 2.5;
  }
  EXPECT_DOUBLE_EQ(BatterBodyHeightPx(s), 700);
  const auto step = DetectBatterFirstStep(s, 360, {});
  ASSERT_TRUE(step);
  EXPECT_EQ(step->frame, 480);
}

TEST(BatterFirstStep, DisplacementOnsetNeedsNoReferencePosition) {
  // The run moves the hips and the left leg from frame 120; the right knee
  // and ankle stay planted. In the series' first frame the left knee and
  // ankle are found 60 px to the right (a pose glitch). Measured from each
  // joint's first position, those two would lie 60 px behind the other
  // runners, and the median of the six displacements (the mean of the 3rd
  // and 4th) would stay with the two planted joints at 0 until the run has
  // gone 60 px, 5.5 frames in (that measure finds the onset at 124). The
  // per-frame median motion takes
  // the glitch's return as one step of two joints out of six, and sums the
  // run's motion from its first frame.
  BodyJointSeries s = AcceleratingBatter(30, 1, 2);
  const BodyJointSeries planted = Batter(30, 1, 0);
  for (size_t t = 0; t < s.px.size(); ++t) {
    s.px[t][kRKnee] = planted.px[t][kRKnee];
    s.px[t][kRAnkle] = planted.px[t][kRAnkle];
  }
  s.px[0][kLKnee].x() += 60;
  s.px[0][kLAnkle].x() += 60;
  const auto step = DetectBatterFirstStep(s, std::nullopt, {});
  ASSERT_TRUE(step);
  EXPECT_EQ(step->frame, 120);
  EXPECT_EQ(step->direction, 1);
}

TEST(BatterFirstStep, DisplacementOnsetIgnoresSwingAndLunge) {
  // No run: the swing moves 4 of 12 joints by 80 px, the median does not move.
  EXPECT_FALSE(DetectBatterFirstStep(Batter(30, 1, 0), 90, {}));
  // A lunge of every joint by 0.9 of the detection distance (leave_body_heights
  // body heights of 280 px) that stays: not a run.
  const double lunge_px = 0.9 * BatterEventsOptions{}.leave_body_heights * 280;
  BodyJointSeries lunge = Batter(30, 1, 0);
  for (size_t t = 100; t < lunge.px.size(); ++t) {
    for (auto& p : lunge.px[t]) p.x() += lunge_px * std::min(1.0, (t - 100) / 10.0);
  }
  EXPECT_FALSE(DetectBatterFirstStep(lunge, 90, {}));
  // A run only the other way than asked for.
  BatterEventsOptions left;
  left.run_direction = RunDirection::kNegativeX;
  EXPECT_FALSE(DetectBatterFirstStep(AcceleratingBatter(30, 1, 2), 90, left));
  EXPECT_EQ(DetectBatterFirstStep(AcceleratingBatter(30, -1, 2), 90, left)->frame, 120);
}

TEST(BatterLegLift, HighestLegAndFootDown) {
  for (LegHeight mode : {LegHeight::kMeanOfBothLegs, LegHeight::kHigherLeg}) {
    BatterEventsOptions o = Gradient();
    o.leg_height = mode;
    const BatterEvents e = DetectBatterEvents(Batter(30, 1, 6), 90, o);
    ASSERT_TRUE(e.first_step && e.leg_lift);
    const BatterLegLift& l = *e.leg_lift;
    EXPECT_EQ(l.window_first_frame, 70);  // r - 20
    EXPECT_EQ(l.window_last_frame, 97);   // r + 7, before s - 10 = 111
    EXPECT_EQ(l.leg_lift_frame, 80);      // the constructed peak
    ASSERT_TRUE(l.rest_leg_y_px && l.foot_down_frame);
    // Rest: the standing leg height (mean of 300 and 380, or that leg alone).
    EXPECT_DOUBLE_EQ(*l.rest_leg_y_px, 340);
    EXPECT_EQ(*l.foot_down_frame, 88);  // first frame back at rest
  }
}

TEST(BatterLegLift, WindowFollowsTheFirstStep) {
  const BodyJointSeries s = Batter(30, 1, 6);
  // A first step at 85 ends the window at 75, while the leg still rises.
  auto l = DetectBatterLegLift(s, 90, 85, {});
  ASSERT_TRUE(l);
  EXPECT_EQ(l->leg_lift_frame, 75);
  // Without a first step the window would end at r + 30 - 10 = 110; the cap
  // r + 7 ends it at 97.
  l = DetectBatterLegLift(s, 90, std::nullopt, {});
  ASSERT_TRUE(l);
  EXPECT_EQ(l->window_last_frame, 97);
  EXPECT_EQ(l->leg_lift_frame, 80);
  // A window wholly outside the series.
  EXPECT_FALSE(DetectBatterLegLift(s, 400, std::nullopt, {}));
}

TEST(BatterLegLift, WindowEndsBeforeTheSwing) {
  // The swing's follow-through raises both knees and ankles by 60 px over
  // frames [102, 112] (peak at 107), above the 35 px load at 80.
  BodyJointSeries s = Batter(30, 1, 0);
  for (int t = 102; t <= 112; ++t) {
    const double v = std::sin(kPi * (t - 102) / 10);
    for (int j : {kLKnee, kLAnkle, BodyJointSlot(CocoJoint::kRightKnee),
                  BodyJointSlot(CocoJoint::kRightAnkle)}) {
      s.px[t][j].y() -= 60 * v * v;
    }
  }
  // No run: no first step; the window [70, 97] holds the load only.
  auto l = DetectBatterLegLift(s, 90, std::nullopt, {});
  ASSERT_TRUE(l);
  EXPECT_EQ(l->leg_lift_frame, 80);
  // Without the cap (the paper's window up to 110) the swing is taken.
  BatterEventsOptions uncapped;
  uncapped.leg_lift_after_release_max = 30;
  l = DetectBatterLegLift(s, 90, std::nullopt, uncapped);
  ASSERT_TRUE(l);
  EXPECT_EQ(l->window_last_frame, 110);
  EXPECT_EQ(l->leg_lift_frame, 107);
  // -1 is no cap at all: the paper's window [r - 20, s - 10] with s = r + 30.
  uncapped.leg_lift_after_release_max = -1;
  l = DetectBatterLegLift(s, 90, std::nullopt, uncapped);
  ASSERT_TRUE(l);
  EXPECT_EQ(l->window_first_frame, 70);
  EXPECT_EQ(l->window_last_frame, 110);
  uncapped.leg_lift_after_release_max = -2;
  EXPECT_THROW(uncapped.Check(), InputError);
}

TEST(BatterLegLift, MissingJointsAndNoRestFrames) {
  BodyJointSeries s = Batter(30, 1, 6);
  // The lifted knee lost at the peak and just after: 79 is the highest left.
  s.valid[80][kLKnee] = s.valid[81][kLKnee] = false;
  auto l = DetectBatterLegLift(s, 90, 121, {});
  ASSERT_TRUE(l);
  EXPECT_EQ(l->leg_lift_frame, 79);
  // A series covering frames 71.. only (same poses): no frame up to
  // l - 10 = 70 to take the resting height from.
  BodyJointSeries late = Batter(30, 1, 6);
  late.first_frame = 71;
  late.px.erase(late.px.begin(), late.px.begin() + 71);
  late.valid.erase(late.valid.begin(), late.valid.begin() + 71);
  l = DetectBatterLegLift(late, 90, 121, {});
  ASSERT_TRUE(l);
  EXPECT_EQ(l->leg_lift_frame, 80);
  EXPECT_FALSE(l->rest_leg_y_px);
  EXPECT_FALSE(l->foot_down_frame);
}

TEST(BatterLegLift, ScalesWithFrameRate) {
  // At 60 fps every window doubles: lift peak at 160, back at rest at 176.
  const BatterEvents e = DetectBatterEvents(Batter(60, -1, 6), 180, Gradient());
  ASSERT_TRUE(e.first_step && e.leg_lift);
  EXPECT_EQ(e.first_step->frame, 241);
  EXPECT_EQ(e.leg_lift->window_first_frame, 140);
  EXPECT_EQ(e.leg_lift->window_last_frame, 194);  // r + 14 (s - 20 = 221)
  EXPECT_EQ(e.leg_lift->leg_lift_frame, 160);
  EXPECT_EQ(e.leg_lift->foot_down_frame, 176);
}

}  // namespace
}  // namespace lego
