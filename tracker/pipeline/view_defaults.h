#pragma once

// Camera-aware defaults of the ball's pixel thresholds. A threshold in pixels
// fits one view only: FMO-C's minimum area of 20 px (the authors' broadcast
// footage) is twice the whole ball seen from behind home plate at 960x540, and
// GBCV's 10 px minimum step is more than that ball moves per frame at 120 fps.
// With a calibrated camera the ball's image along the mound-plate corridor is
// predicted (tracker/ball/ball_image_model.h) and the thresholds follow from
// it by the rules below; an option given explicitly still wins
// (TrackerOptionsSource::Resolve). Formulas and measurements: docs/cli.md,
// "Camera-aware defaults".

#include <optional>

#include "tracker/ball/ball_image_model.h"
#include "tracker/ball/fmoc.h"
#include "tracker/ball/gbcv.h"
#include "tracker/core/camera.h"

namespace lego {

// The rules that turn the predicted ball image into thresholds. Each share is
// a safety margin against the prediction: the corridor is nominal, detection
// loses the faint rim of a blurred ball, and the centroid of a partly
// occluded ball moves less than the ball.
struct ViewDefaultsOptions {
  // Derive the thresholds at all (false: the plain defaults for every view).
  bool enabled = true;
  BallImageModelOptions ball;
  // fmoc.min_area_px = floor(area_share * smallest blurred-ball area), within
  // [min_area_floor_px, min_area_ceiling_px]. In (0, 1]: higher rejects more
  // noise specks but loses the ball where FMO-C keeps only part of it (the
  // three-frame rule removes the overlap with the neighbouring frames).
  double area_share = 0.5;
  int min_area_floor_px = 3;
  // A large ball does not raise the area beyond this: where a streaked ball
  // passes in front of a light uniform, FMO-C keeps only a small part of it
  // (from the batter's side, a 11 px ball streaked over 12 px left 12-20 px).
  int min_area_ceiling_px = 12;
  // fmoc.k = the smallest frame step in which the slowest pitch moves at
  // least step_length_share of its blurred length d + streak (at most
  // max_frame_step). FMO-C's three-frame rule erases the part of the ball
  // that overlaps its images k frames before and after, so a ball that moves
  // less than its own length per frame (toward the camera, at a high frame
  // rate) needs k > 1. Larger k also lets slower clutter through. In (0, 1].
  double step_length_share = 0.75;
  int max_frame_step = 4;
  // gbcv.min_dist_px = step_share * the slowest pitch's smallest step, at
  // most min_dist_ceiling_px (the paper's 10). In (0, 1]: higher prunes more
  // slow clutter but loses the ball where it moves slowest in the image
  // (toward or away from the camera).
  double step_share = 0.5;
  double min_dist_ceiling_px = 10;
  // When > 0 (then >= 1): gbcv.max_dist_px = max_step_factor * the fastest
  // pitch's largest step + the largest diameter, at least min_dist + 1 and
  // at most the plain max_dist_px. Higher admits accelerating noise; lower
  // loses a fast pitch. 0: no derived maximum, the plain max_dist_px (none,
  // the paper's) stays. On the ablation plays 2 and 0 score the same; on
  // the CI set's centre-field block (640x360, 30 fps) 0 lets clutter steps
  // into the ball's chains and its F1 falls from 0.28 to 0.
  double max_step_factor = 2;
  // fmoc.min_level = level_at_full_contrast * the fastest pitch's contrast
  // share d / (d + streak), within [min_level_floor, level_at_full_contrast]:
  // a sharp ball affords a high floor against noise, a streaked ball, whose
  // peak contrast is diluted over its streak, needs a lower one.
  double level_at_full_contrast = 15;
  double min_level_floor = 5;

  // Throws lego::InputError naming the field and the broken constraint.
  void Check() const;
};

// The thresholds derived for one camera, and what they came from.
struct ViewBallThresholds {
  BallImageProfile ball;
  int fmoc_k = 1;
  // 0 when k > 1: the previous D images hold the ball's own overlapping
  // images then (the authors suppress jitter at k = 1 only); else the plain
  // default.
  int fmoc_jitter_frames = 0;
  int fmoc_min_area_px = 0;
  double fmoc_min_level = 0;
  double gbcv_min_dist_px = 0;
  double gbcv_max_dist_px = 0;
};

// The rules, with d, streak and step from the prediction (slowest pitch
// unless noted):
//   k           = min k >= 1 with k * min step >= step_length_share *
//                 (d + streak) at the corridor point where that is hardest
//   jitter      = 0 if k > 1, else FmocOptions' default
//   min_area_px = clamp(floor(area_share * min(pi/4 d^2 + d * streak)),
//                       min_area_floor_px, min_area_ceiling_px)
//   min_level   = clamp(level_at_full_contrast * min d / (d + streak_fastest),
//                       min_level_floor, level_at_full_contrast)
//   min_dist_px = min(step_share * min step, min_dist_ceiling_px)
//   max_dist_px = clamp(max_step_factor * max step (fastest) + max d,
//                       min_dist_px + 1, 200)
// nullopt when the camera does not see the corridor (or has no frame rate):
// the plain defaults apply. Throws lego::InputError when options.Check()
// fails.
std::optional<ViewBallThresholds> DeriveViewBallThresholds(const Camera& camera,
                                                           const ViewDefaultsOptions& options);

// The rules above applied to a predicted ball image.
ViewBallThresholds ThresholdsFromBallImage(const BallImageProfile& ball,
                                           const ViewDefaultsOptions& options);

// Writes the derived thresholds into the options they belong to.
void ApplyViewBallThresholds(const ViewBallThresholds& derived, FmocOptions* fmoc,
                             GbcvOptions* gbcv);

}  // namespace lego
