#pragma once

// The batter's events from his joint trajectories (paper appendix C.1 "Batter's
// first step" and C.2 "Raise of the batter's leg"):
//  * first step: the first frame where the x-gradient of the joints (their
//    median) exceeds a threshold, lowering the threshold until a frame is
//    found (the paper's gradient method, the labels its LSTM was trained on);
//  * leg lift l: the frame in [r - 20, min(s - 10, r + 7)] where the leg is
//    highest (smallest mean knee/ankle y), r the release frame, s the first
//    step (the paper's window, ended before the swing);
//  * foot down g: the frame in [l, l + foot_down_range] whose leg height is
//    closest to the resting height m, the mean leg height over the frames up
//    to l - 10.
// All frame counts are the paper's at 30 fps and are scaled by fps / 30.

#include <optional>
#include <vector>

#include "tracker/players/batter_run_view.h"
#include "tracker/players/body_joint_series.h"

namespace lego {

// Which way the batter runs toward first base in the image.
enum class RunDirection {
  // Threshold |gradient| (the authors' code): any sideways motion counts, so a
  // big lunge back from the plate can be taken for the first step.
  kEither,
  // Threshold the gradient along +x (first base to the image's right) or -x.
  // Best when the camera is calibrated: project first base and the plate.
  kPositiveX,
  kNegativeX,
  // The sign of the median joint's net x displacement from the start of the
  // search window to the end of the series: a batter who runs ends far from
  // where he stood. Wrong when he does not run (walk, strikeout) or the clip
  // ends before he has moved. Falls back to kEither when no joint has two
  // found samples from the window start on.
  kInfer,
};

// How the first step is found.
enum class FirstStepMethod {
  // The paper's gradient method: the first frame where the median joint
  // x-gradient exceeds a threshold, lowered until a frame is found. A
  // threshold on speed fires only once the runner is fast: an accelerating
  // start (a 0.8 s speed build-up, as a sprinter's) is found 0.3-0.7 s late.
  kGradientThreshold,
  // The run is found where the batter's x motion (the median of his joints'
  // motion, summed frame by frame) has gone leave_body_heights body heights
  // from its extreme since the window start (a swing or a lunge moves him
  // far less); its onset is then the frame t0 of the least-squares fit of
  // "at rest, then constant acceleration" (x = c for t < t0, c + a (t -
  // t0)^2 after, a > 0 in the run direction) to that motion over the
  // onset_window frames before.
  // This is the moment the paper's manually corrected labels mark: the start
  // of the run, not the frame it gets fast.
  kDisplacementOnset,
};

// Parameters of the batter's event detectors, frame counts at 30 fps. The
// paper's numbers are kept where it gives them (threshold 4 px/frame lowered
// by 0.3 down to 0.4, windows r - 20, s - 10, l - 10, foot down within 10
// frames, first step in [r + 10, r + 50]); two defaults are not the paper's:
// the first step by displacement onset (the paper: the gradient threshold)
// and the leg-lift window's cap at r + 7 frames (the paper: none).
// scenes/profiles/paper.json selects the paper's; docs/cli.md lists every
// deviation and what it gains.
struct BatterEventsOptions {
  // --- first step ---
  FirstStepMethod first_step_method = FirstStepMethod::kDisplacementOnset;
  // kDisplacementOnset: the run is found once the median joint x has moved
  // this many body heights (> 0; the batter's median height over the series,
  // from the highest to the lowest found joint of a frame) in the run
  // direction from its extreme since the window start. Resolution and
  // distance independent. Lower finds a run sooner but may take a big lunge
  // or stride for one; higher needs more of the run in the clip.
  // How this default was chosen: docs/measurements.md, "leave_body_heights".
  double leave_body_heights = 0.3;
  // kDisplacementOnset: joints whose median motion is summed (slots into
  // kBodyJoints). Hips, knees and ankles: the arms' swing and follow-
  // through move six of the twelve joints and, measured along a foreshortened
  // run, reach twice as far as the legs before the batter runs.
  std::vector<int> displacement_joints = {6, 7, 8, 9, 10, 11};
  // kDisplacementOnset: frames (at reference_fps, >= 2) before the detection
  // searched for the onset and fitted; an onset further back is found at the
  // window's start. Must reach back to the onset: the run covers
  // leave_body_heights in ~0.3-0.5 s. Longer averages more pose noise, but
  // reaches into the swing's follow-through, which often ends only a few
  // frames before the step: the fit then takes the follow-through's motion
  // for the start of the run and finds it early. Shorter finds an onset
  // further back than the window late, at the window's start.
  // How this default was chosen: docs/measurements.md, "onset_window".
  int onset_window = 9;
  // kDisplacementOnset with a run view (a calibrated block): the displacement
  // is the median joint motion along the run's image direction, converted to
  // the image length the same metres would have across the view
  // (px_per_m_upright / px_per_m_along_run), and the run direction is known.
  // Without it, or false: image x as the paper (run_direction applies). A
  // camera near the first-base line sees the runner come toward it, and image
  // x reaches leave_body_heights only after a long, late stretch of the run.
  bool use_run_view = true;
  // kGradientThreshold: starting threshold on the median joint x-gradient, pixels per frame at
  // reference_fps (> 0; scaled by reference_fps / fps, so it is a fixed image
  // speed, 120 px/s by default). Not scaled with the image size: the lowering
  // below adapts it to a video. Higher finds only a clear run; lower lets the
  // swing's hip and leg motion through.
  double gradient_threshold_px = 4;
  // Step (> 0) by which the threshold is lowered while no frame exceeds it.
  // Smaller finds a slow start more precisely, at more passes over the series.
  double threshold_step_px = 0.3;
  // Give up (no first step) once the threshold falls below this (> 0, <=
  // gradient_threshold_px), in the same units. Lower finds a slow jog, but
  // also mere noise of a batter who never runs.
  double min_gradient_threshold_px = 0.4;
  // Consecutive frames (>= 1) over the threshold needed; the first of them is
  // the first step. The authors' code needs 2 (its minimum_sequ_len = 1 means
  // one successor). More rejects one-frame pose glitches but delays nothing
  // for a real run, whose speed keeps rising.
  int min_run_frames = 2;
  // Joints whose x-gradients enter the median (slots into kBodyJoints; the
  // authors use all 12). The median ignores the arms' swing as long as fewer
  // than half the joints swing.
  std::vector<int> gradient_joints = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11};
  RunDirection run_direction = RunDirection::kEither;
  // When the release frame r is known, the first step is searched in
  // [r + first_step_after_release_min, r + first_step_after_release_max]
  // (the paper's LSTM window [r + 10, r + 50]: the first step comes ~30
  // frames after release). 0 <= min <= max.
  int first_step_after_release_min = 10;
  int first_step_after_release_max = 50;

  // --- leg lift and foot down ---
  // The leg lift is searched in [r - leg_lift_before_release, s -
  // leg_lift_before_first_step] (paper: 20 and 10; both >= 0). Without a first
  // step, s = r + first_step_default_after_release (the authors' r + 30).
  int leg_lift_before_release = 20;
  int leg_lift_before_first_step = 10;
  int first_step_default_after_release = 30;
  // The window also ends at r + leg_lift_after_release_max (>= 0; -1: no
  // cap, the paper's window): the lift
  // comes before the swing, which starts about 0.22-0.3 s after the release
  // (a 0.4-0.5 s flight less a ~0.15 s swing), while s - 10 is r + 0.4 s or
  // later (r + 0.67 s without a first step): without the cap the window
  // spans the swing and its follow-through, whose knees and ankles can rise
  // higher than the small load. Larger reaches the lift of a batter facing a
  // slow pitch; smaller cuts it.
  int leg_lift_after_release_max = 7;
  // The resting leg height m is the mean over frames first_frame .. l -
  // rest_before_lift (paper: 10, >= 0).
  int rest_before_lift = 10;
  // Foot down is searched in [l, l + foot_down_range] (paper's r: "10-20
  // frames"; the authors' code uses 10; >= 1). Longer reaches a slow step, but
  // also the stride of the swing itself.
  int foot_down_range = 10;
  // How the leg height y^t is measured (the paper: mean of knees and ankles).
  LegHeight leg_height = LegHeight::kMeanOfBothLegs;

  // Frame rate (> 0) at which every frame count and the pixel-per-frame
  // thresholds above are given (the paper's 30 fps). Set it to the video's fps
  // to use the numbers unscaled.
  double reference_fps = kPaperFps;

  // Throws lego::InputError naming the field and the broken constraint.
  void Check() const;
};

// The first step and how it was found.
struct BatterFirstStep {
  int frame = 0;
  // The threshold level (px/frame at the series' fps) at which it was found.
  double threshold_px_per_frame = 0;
  // +1 or -1: the direction thresholded (the gradient's sign at `frame` for
  // RunDirection::kEither).
  int direction = 0;
};

// The batter's height in pixels: the median over frames with at least 6
// found joints of (largest - smallest found joint y); 0 when no frame has.
double BatterBodyHeightPx(const BodyJointSeries& batter);

// The onset t0 of the least-squares fit of x(t) = c (t < t0), c + a (t -
// t0)^2 (t >= t0), a * direction > 0, to the samples x[i] at frames
// first_frame + i with valid[i], t0 searched over [t0_min, t0_max] (frames);
// ties go to the earliest. nullopt when no candidate gives a > 0 or fewer
// than 3 samples are valid.
std::optional<int> FitRestThenAccelerationOnset(const std::vector<double>& x,
                                                const std::vector<bool>& valid, int first_frame,
                                                int direction, int t0_min, int t0_max);

// The batter's first step with options.first_step_method. kGradientThreshold
// (the paper's): scans threshold levels gradient_threshold_px,
// minus threshold_step_px, ... (scaled to the series' fps) down to
// min_gradient_threshold_px, and at the first level where min_run_frames
// consecutive frames of the search window have a median x-gradient beyond it
// (in the run direction), returns the first of those frames. The gradient of
// a joint at frame t is (x(t+1) - x(t-1)) / 2 when both neighbours are found,
// else the one-sided difference with t; a frame needs gradients of at least
// half the gradient joints. The window is [r + first_step_after_release_min,
// r + first_step_after_release_max] (scaled) when `release_frame` is given,
// else the whole series. nullopt when no level finds a run.
// kDisplacementOnset: the same window and run direction; the batter's
// displacement is his motion summed frame by frame from the window start less
// onset_window, each frame adding the median over the displacement joints of
// their x motion since the previous frame (no joint's reference position
// enters, so one joint's noisy first sample cannot offset it); the first
// window frame e where it lies leave_body_heights * BatterBodyHeightPx beyond
// its extreme since the window start (beyond the minimum for +x, the maximum for -x;
// either for kEither, whichever comes first) detects the run, and the first
// step is FitRestThenAccelerationOnset over [e - onset_window, e]; nullopt
// when no frame gets that far. threshold_px_per_frame is then 0. With
// `run_view` (and options.use_run_view) the displacement is measured along
// the run's image direction instead of x (see use_run_view) and direction is
// +1. Throws lego::InputError on bad options or a bad series.
std::optional<BatterFirstStep> DetectBatterFirstStep(const BodyJointSeries& batter,
                                                     std::optional<int> release_frame,
                                                     const BatterEventsOptions& options,
                                                     const BatterRunView* run_view = nullptr);

// Leg lift and foot down.
struct BatterLegLift {
  // l: the frame of the highest leg in the window (ties: earliest).
  int leg_lift_frame = 0;
  // g: the frame in [l, l + foot_down_range] closest to the resting height m
  // (ties: earliest); nullopt when m is unknown (no leg height before l - 10).
  std::optional<int> foot_down_frame;
  // m, in pixels (image y).
  std::optional<double> rest_leg_y_px;
  // The leg-lift window searched, in video frames.
  int window_first_frame = 0;
  int window_last_frame = 0;
};

// The paper's leg lift and foot down given the release frame r and, when
// known, the first step s. nullopt when the window is empty or holds no frame
// with a leg height. Throws lego::InputError on bad options or a bad series.
std::optional<BatterLegLift> DetectBatterLegLift(const BodyJointSeries& batter, int release_frame,
                                                 std::optional<int> first_step_frame,
                                                 const BatterEventsOptions& options);

// All of the batter's events.
struct BatterEvents {
  std::optional<BatterFirstStep> first_step;
  // Only with a release frame (its window is anchored there).
  std::optional<BatterLegLift> leg_lift;
};

// DetectBatterFirstStep, then DetectBatterLegLift with that first step when a
// release frame is given. Cost: O(frames * joints * threshold levels), well
// under a millisecond for a play.
BatterEvents DetectBatterEvents(const BodyJointSeries& batter, std::optional<int> release_frame,
                                const BatterEventsOptions& options,
                                const BatterRunView* run_view = nullptr);

}  // namespace lego
