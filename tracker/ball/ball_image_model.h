#pragma once

// What a pitch looks like in one calibrated camera, predicted without any
// video: the ball's image diameter, its motion per frame and its blur streak
// along the mound-plate corridor, for the slowest and the fastest plausible
// pitch. The tracker's pixel thresholds (FMO-C's area, GBCV's step limits)
// follow from these numbers (tracker/pipeline/view_defaults.h), so that a
// camera close to the flight and one far from it both get thresholds that fit
// their ball.

#include <Eigen/Core>
#include <optional>

#include "tracker/core/camera.h"
#include "tracker/core/units.h"

namespace lego {

struct BallImageModelOptions {
  // The corridor: a straight flight from a typical release point to the
  // centre of the plate's front edge at mid-zone height (world metres; the
  // same ends as PitchSelectionOptions). Gravity and break bend a real pitch
  // by well under a metre, which changes the image numbers by a few percent.
  Eigen::Vector3d release_point_m{0.0, 16.8, 1.8};
  Eigen::Vector3d plate_point_m{0.0, 0.4318, 0.8};
  // Plausible pitch speeds (mph, 0 < min < max): the paper keeps per-frame
  // speeds in 60-105 mph. The slowest sets the smallest motion per frame, the
  // fastest the largest motion and the longest streak.
  double min_speed_mph = 60;
  double max_speed_mph = 105;
  // Regulation ball: 9.125 in circumference (REFERENCE.md).
  double ball_diameter_m = 9.125 * kMetersPerInch / kPi;
  // Points sampled along the corridor (>= 2), ends included.
  int samples = 33;

  // Throws lego::InputError naming the field and the broken constraint.
  void Check() const;
};

// The ball's image along the part of the corridor that the camera sees. All
// lengths in pixels; "step" is the centre's motion from one frame to the next.
struct BallImageProfile {
  int samples_in_view = 0;  // corridor samples in front of the camera and in the image
  double min_diameter_px = 0;
  double max_diameter_px = 0;
  // Slowest pitch: the smallest step anywhere on the corridor.
  double min_step_px = 0;
  // Fastest pitch: the largest step anywhere on the corridor.
  double max_step_px = 0;
  // Streak length (motion during the shutter) of the slowest and fastest pitch.
  double min_streak_px = 0;
  double max_streak_px = 0;
  // Smallest area of the blurred ball image, pi/4 d^2 + d * streak, over the
  // corridor (slowest pitch: the shortest streak).
  double min_footprint_px = 0;
  // Smallest ratio step / (d + streak) over the corridor, slowest pitch: how
  // far the ball moves per frame in units of its own blurred length. Below 1
  // the ball images of consecutive frames overlap.
  double min_step_per_length = 0;
  // Smallest blur dilution d / (d + streak), fastest pitch: a streaked ball's
  // peak contrast falls roughly by this factor, since each pixel sees the ball
  // for only that share of the exposure.
  double min_contrast_share = 1;
};

// Projects the corridor through `camera` (distortion included) at the slowest
// and fastest speed. nullopt when no corridor sample is in front of the camera
// and inside the image, or when the camera has no frame rate. Throws
// lego::InputError when options.Check() fails.
std::optional<BallImageProfile> PredictBallImage(const Camera& camera,
                                                 const BallImageModelOptions& options = {});

}  // namespace lego
