#include "tracker/pipeline/view_defaults.h"

#include <gtest/gtest.h>

#include "tracker/core/input_error.h"
#include "tracker/core/units.h"

namespace lego {
namespace {

// A ball 4 px across with a 1 px streak when slowest and 4 px when fastest,
// moving 2 to 20 px per frame.
BallImageProfile HandWorkedBall() {
  BallImageProfile b;
  b.samples_in_view = 10;
  b.min_diameter_px = 4;
  b.max_diameter_px = 5;
  b.min_step_px = 2;
  b.max_step_px = 20;
  b.min_streak_px = 1;
  b.max_streak_px = 4;
  b.min_footprint_px = 0.25 * kPi * 16 + 4 * 1;  // 16.566
  b.min_step_per_length = 2.0 / (4 + 1);         // 0.4
  b.min_contrast_share = 4.0 / (4 + 4);          // 0.5
  return b;
}

// The derived maximum step with max_step_factor 2 (0, the default, derives none).
ViewDefaultsOptions WithMaxStep() {
  ViewDefaultsOptions o;
  o.max_step_factor = 2;
  return o;
}

TEST(ThresholdsFromBallImage, HandWorkedExample) {
  const ViewBallThresholds t = ThresholdsFromBallImage(HandWorkedBall(), WithMaxStep());
  // k: 0.75 / 0.4 = 1.875 -> 2 frames; with k > 1 no jitter suppression.
  EXPECT_EQ(t.fmoc_k, 2);
  EXPECT_EQ(t.fmoc_jitter_frames, 0);
  // Area: floor(0.5 * 16.566) = 8.
  EXPECT_EQ(t.fmoc_min_area_px, 8);
  // Level: 15 * 0.5.
  EXPECT_DOUBLE_EQ(t.fmoc_min_level, 7.5);
  // Steps: 0.5 * 2 and 2 * 20 + 5.
  EXPECT_DOUBLE_EQ(t.gbcv_min_dist_px, 1.0);
  EXPECT_DOUBLE_EQ(t.gbcv_max_dist_px, 45.0);
  // With max_step_factor 0 no maximum is derived: the plain (none) stays.
  ViewDefaultsOptions none;
  none.max_step_factor = 0;
  EXPECT_DOUBLE_EQ(ThresholdsFromBallImage(HandWorkedBall(), none).gbcv_max_dist_px,
                   GbcvOptions{}.max_dist_px);
}

TEST(ThresholdsFromBallImage, BoundsHold) {
  BallImageProfile big = HandWorkedBall();
  big.min_footprint_px = 500;   // a ball close to the camera
  big.min_step_per_length = 3;  // moves three lengths per frame
  big.min_step_px = 80;         // fast in the image
  big.max_step_px = 150;
  big.min_contrast_share = 1.0;  // no streak
  const ViewBallThresholds t = ThresholdsFromBallImage(big, {});
  EXPECT_EQ(t.fmoc_k, 1);
  EXPECT_EQ(t.fmoc_jitter_frames, FmocOptions{}.jitter_frames);
  EXPECT_EQ(t.fmoc_min_area_px, ViewDefaultsOptions{}.min_area_ceiling_px);
  EXPECT_DOUBLE_EQ(t.fmoc_min_level, 15.0);
  EXPECT_DOUBLE_EQ(t.gbcv_min_dist_px, 10.0);   // the paper's ceiling
  EXPECT_DOUBLE_EQ(t.gbcv_max_dist_px, 305.0);  // 2 * 150 + 5, below the plain 1e6

  BallImageProfile tiny = HandWorkedBall();
  tiny.min_footprint_px = 2;        // floor(1) -> the 3 px floor
  tiny.min_step_per_length = 0.05;  // 15 frames needed: capped at 4
  tiny.min_contrast_share = 0.1;    // 1.5 -> the 5 floor
  const ViewBallThresholds u = ThresholdsFromBallImage(tiny, {});
  EXPECT_EQ(u.fmoc_min_area_px, 3);
  EXPECT_EQ(u.fmoc_k, 4);
  EXPECT_DOUBLE_EQ(u.fmoc_min_level, 5.0);
}

TEST(ThresholdsFromBallImage, AppliesToTheirOptions) {
  const ViewBallThresholds t = ThresholdsFromBallImage(HandWorkedBall(), WithMaxStep());
  FmocOptions fmoc;
  GbcvOptions gbcv;
  const GbcvOptions plain;
  ApplyViewBallThresholds(t, &fmoc, &gbcv);
  EXPECT_EQ(fmoc.k, 2);
  EXPECT_EQ(fmoc.jitter_frames, 0);
  EXPECT_EQ(fmoc.min_area_px, 8);
  EXPECT_DOUBLE_EQ(fmoc.min_level, 7.5);
  EXPECT_DOUBLE_EQ(gbcv.min_dist_px, 1.0);
  EXPECT_DOUBLE_EQ(gbcv.max_dist_px, 45.0);
  EXPECT_DOUBLE_EQ(gbcv.confidence_threshold, plain.confidence_threshold);  // untouched
  EXPECT_NO_THROW(fmoc.Check());
  EXPECT_NO_THROW(gbcv.Check());
}

TEST(ViewDefaultsOptions, CheckNamesTheField) {
  ViewDefaultsOptions o;
  o.min_area_ceiling_px = o.min_area_floor_px - 1;
  try {
    o.Check();
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "ViewDefaultsOptions.min_area_ceiling_px");
  }
  o = {};
  o.step_length_share = 0;
  EXPECT_THROW(ThresholdsFromBallImage(HandWorkedBall(), o), InputError);
}

}  // namespace
}  // namespace lego
