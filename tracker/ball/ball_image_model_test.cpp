#include "tracker/ball/ball_image_model.h"

#include <gtest/gtest.h>

#include "tracker/core/input_error.h"

namespace lego {
namespace {

// A camera `distance_m` to the first-base side of the corridor's midpoint,
// looking along -x: every corridor point lies in the plane x = 0, at depth
// `distance_m`, so a pinhole maps lengths in that plane by f / distance
// exactly (no distortion).
Camera SideCamera(double distance_m, double fps) {
  const Eigen::Vector3d mid(0.0, 8.6, 1.3);
  Camera c = Camera::LookAt("side", mid + Eigen::Vector3d(distance_m, 0, 0), mid, 1920, 1080, 30);
  c.fps = fps;
  c.shutter_s = 0.002;
  return c;
}

TEST(PredictBallImage, SideViewMatchesThePinholeScale) {
  const BallImageModelOptions options;
  const Camera cam = SideCamera(60, 120);
  const auto profile = PredictBallImage(cam, options);
  ASSERT_TRUE(profile);
  EXPECT_EQ(profile->samples_in_view, options.samples);
  const double scale = cam.fx / 60.0;  // px per metre in the plane x = 0
  const double slow = MphToMps(options.min_speed_mph), fast = MphToMps(options.max_speed_mph);
  // The motion lies in the plane: steps and streaks are exact.
  EXPECT_NEAR(profile->min_step_px, scale * slow / 120, 1e-9);
  EXPECT_NEAR(profile->max_step_px, scale * fast / 120, 1e-9);
  EXPECT_NEAR(profile->min_streak_px, scale * slow * 0.002, 1e-9);
  EXPECT_NEAR(profile->max_streak_px, scale * fast * 0.002, 1e-9);
  // The ball's diameter: f d / 60 on the axis, up to 1 / cos^2 of the 8 deg
  // off-axis angle at the corridor's ends (a sphere images as an ellipse).
  const double d = scale * options.ball_diameter_m;
  EXPECT_GE(profile->min_diameter_px, d * (1 - 1e-9));
  EXPECT_LE(profile->max_diameter_px, d * 1.02);
  const double streak = scale * slow * 0.002;
  EXPECT_NEAR(profile->min_footprint_px, 0.25 * kPi * d * d + d * streak,
              0.05 * (0.25 * kPi * d * d + d * streak));
  EXPECT_NEAR(profile->min_step_per_length, (scale * slow / 120) / (d + streak),
              0.03 * profile->min_step_per_length);
  EXPECT_NEAR(profile->min_contrast_share, d / (d + scale * fast * 0.002),
              0.03 * profile->min_contrast_share);
}

TEST(PredictBallImage, ScalesInverselyWithDistanceAndFrameRate) {
  const auto near = PredictBallImage(SideCamera(40, 120));
  const auto far = PredictBallImage(SideCamera(80, 120));
  const auto fast_camera = PredictBallImage(SideCamera(40, 240));
  ASSERT_TRUE(near && far && fast_camera);
  EXPECT_NEAR(far->min_step_px, 0.5 * near->min_step_px, 1e-9);
  EXPECT_NEAR(far->max_streak_px, 0.5 * near->max_streak_px, 1e-9);
  EXPECT_NEAR(far->min_diameter_px, 0.5 * near->min_diameter_px, 0.02 * near->min_diameter_px);
  // Twice the frame rate: half the motion per frame, the same ball and streak.
  EXPECT_NEAR(fast_camera->max_step_px, 0.5 * near->max_step_px, 1e-9);
  EXPECT_DOUBLE_EQ(fast_camera->min_diameter_px, near->min_diameter_px);
  EXPECT_DOUBLE_EQ(fast_camera->max_streak_px, near->max_streak_px);
}

TEST(PredictBallImage, NothingWhenTheCorridorIsOutOfView) {
  const Eigen::Vector3d mid(0.0, 8.6, 1.3);
  // Looking away from the field.
  Camera away = Camera::LookAt("away", mid + Eigen::Vector3d(60, 0, 0),
                               mid + Eigen::Vector3d(120, 0, 0), 1920, 1080, 30);
  away.fps = 120;
  EXPECT_FALSE(PredictBallImage(away));
  Camera no_fps = SideCamera(60, 120);
  no_fps.fps = 0;
  EXPECT_FALSE(PredictBallImage(no_fps));
}

TEST(PredictBallImage, OnlyThePartInViewCounts) {
  // Aimed at the plate end with a narrow lens: the release end is outside.
  const Eigen::Vector3d plate(0.0, 0.4318, 0.8);
  Camera cam = Camera::LookAt("plate", plate + Eigen::Vector3d(30, 0, 0), plate, 960, 540, 10);
  cam.fps = 60;
  const BallImageModelOptions options;
  const auto profile = PredictBallImage(cam, options);
  ASSERT_TRUE(profile);
  // Half width of the view in the plane x = 0: 30 m * tan(5 deg) = 2.62 m of
  // the 16.4 m corridor, of which the plate end shows 2.62 m: 33 samples
  // spaced 0.51 m (in y; the corridor also drops 1 m) put 6 in view.
  EXPECT_GT(profile->samples_in_view, 3);
  EXPECT_LT(profile->samples_in_view, 9);
}

TEST(BallImageModelOptions, CheckNamesTheField) {
  BallImageModelOptions options;
  options.max_speed_mph = options.min_speed_mph;
  try {
    options.Check();
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "BallImageModelOptions.max_speed_mph");
  }
  options = {};
  options.samples = 1;
  EXPECT_THROW(PredictBallImage(SideCamera(60, 120), options), InputError);
}

}  // namespace
}  // namespace lego
