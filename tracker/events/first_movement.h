#pragma once

// The pitcher's first movement (paper appendix C.3, "Pitcher's first
// movement"): FMO-C motion candidates are matched to the pitcher's knees and
// ankles frame by frame; the first movement is the first hit of the earliest
// run of at least theta_min_length hits whose first and last hits are less
// than theta_max_apart frames apart, refined to the frame within +-p
// (refine_half_window) where the leg is highest.

#include <Eigen/Core>
#include <array>
#include <optional>
#include <vector>

#include "tracker/ball/fmoc.h"
#include "tracker/players/body_joint_series.h"

namespace lego {

// FMO-C settings of the first-movement call site in the authors' code: frame
// step k = 3 (the paper's best speed sensitivity: motion over 0.1 s at 30 fps),
// minimum area 40 px (their notebook's MIN_AREA), no jitter suppression (their
// code only suppresses jitter when k = 1: with k = 3 it would erase most of a
// slowly rising leg). Other fields are FmocOptions' defaults.
inline FmocOptions DefaultFirstMovementFmocOptions() {
  FmocOptions o;
  o.k = 3;
  o.min_area_px = 40;
  o.jitter_frames = 0;
  return o;
}

// Parameters of the first-movement detector. The paper's numbers (b =
// leg_radius_factor = 1, theta_min_length = 5, theta_max_apart = 10, p =
// refine_half_window = 10 at 30 fps, a hard refinement window).
struct FirstMovementOptions {
  // How the candidates passed to DetectFirstMovement should be computed (use
  // FirstMovementFmocOptions() to get them at the video's frame rate). The
  // detector itself only checks these.
  FmocOptions fmoc = DefaultFirstMovementFmocOptions();

  // leg_radius_factor > 0 (the paper's b): a candidate is "at the leg" when
  // its centroid is closer than leg_radius_factor times the mean knee-ankle
  // distance (both legs, this frame) to a knee or ankle. The radius scales
  // with the player's image size, so it is resolution independent. Larger
  // accepts motion farther from the joints (noisy pose, blurry leg) but also
  // the arms' and the glove's motion near the knees.
  double leg_radius_factor = 1;

  // theta_min_length >= 1: hits needed in a run. Larger ignores short leg
  // twitches before the delivery (the paper's frame 56 example) but misses a
  // quick, slide-step leg lift whose motion is found in few frames.
  int theta_min_length = 5;
  // theta_max_apart >= theta_min_length: the first and the theta_min_length-th
  // hit of the run must be less than this many frames apart, so gaps without
  // a hit are tolerated up to theta_max_apart - theta_min_length frames in
  // total. Larger tolerates more missed frames but chains isolated early hits
  // into a run.
  int theta_max_apart = 10;

  // Refine the run's first hit n to the frame in [n - p, n + p] where the leg
  // is highest (the paper's "refined" output, its most stable definition).
  bool refine = true;
  // refine_half_window >= 0 (the paper's p): half-width of the refinement
  // window, in frames at reference_fps. Too small stops short of the leg's
  // peak; too large can reach the leg's peak of a later phase.
  int refine_half_window = 10;
  // When the highest leg of [n - p, n + p] is at the window's edge, the leg
  // is still rising there (the run started early, at the first stir of the
  // delivery, or late): follow it, repeating the search over the next p
  // frames beyond that edge until the highest leg lies inside, so the result
  // is the leg's peak the paper's refinement means. False keeps the window
  // hard (the authors' code).
  // Default false (the paper's): on the ablation plays it changed no score.
  bool follow_rising_leg = false;
  // peak_fit_half_window >= 0: when > 0, the refined frame is the vertex of
  // the least-squares parabola through the leg heights of the frames within
  // this many frames of the highest one (rounded; kept only when the parabola
  // opens downward in the image's height, i.e. has a minimum of y, and its
  // vertex lies inside those frames). The leg's peak is flat: pose noise of
  // a fraction of a pixel moves the single highest frame by several frames
  // at 120 fps, while the parabola averages the noise over the whole crest.
  // 0 keeps the single highest frame (the paper).
  int peak_fit_half_window = 0;
  // How the leg's height is measured for the refinement (the paper: mean y of
  // both knees and ankles).
  LegHeight leg_height = LegHeight::kMeanOfBothLegs;

  // The frame rate (> 0) at which fmoc.k, theta_min_length, theta_max_apart,
  // refine_half_window and peak_fit_half_window are given (the paper's 30 fps).
  // They are scaled by fps / reference_fps (rounded, at least 1; the half
  // windows at least 0), so they keep their durations at other frame rates.
  // Set it to the video's fps to use the numbers as frames unchanged.
  double reference_fps = kPaperFps;

  // Throws lego::InputError naming the field and the broken constraint
  // (including fmoc's fields, as FmocOptions::Check does).
  void Check() const;
};

// options.fmoc with k scaled to `fps` (k * fps / reference_fps, rounded, >= 1):
// the FMO-C settings to compute DetectFirstMovement's candidates with. Throws
// lego::InputError on bad options or fps.
FmocOptions FirstMovementFmocOptions(const FirstMovementOptions& options, double fps);

// The detector's answer and what it was based on.
struct FirstMovementResult {
  // The first movement frame: refined_frame when options.refine and a leg
  // height was found in the window, else run_first_frame; nullopt when no run
  // qualifies.
  std::optional<int> frame;
  // Every frame with a candidate at the leg, increasing.
  std::vector<int> hit_frames;
  // The run: its first hit and its theta_min_length-th hit (video frames).
  std::optional<int> run_first_frame;
  std::optional<int> run_last_frame;
  // Frame of the highest leg within +-p of run_first_frame (ties: earliest),
  // followed beyond the window's edge with follow_rising_leg, moved to the
  // fitted parabola's vertex with peak_fit_half_window; nullopt when not
  // refining or no leg height was found there.
  std::optional<int> refined_frame;
  // The single highest frame before the parabola fit (= refined_frame without it).
  std::optional<int> highest_leg_frame;
  // The windows actually used, in frames at the series' fps.
  int min_length_frames = 0;
  int max_apart_frames = 0;
  int refine_half_window_frames = 0;
  int peak_fit_half_window_frames = 0;
};

// The vertex of the least-squares parabola y = a (f - h)^2 + b (f - h) + c
// through the (frame, y) samples with |f - h| <= half_window, rounded to a
// frame; nullopt when fewer than 3 distinct frames, a <= 0 (no minimum of y)
// or the vertex lies outside [h - half_window, h + half_window].
std::optional<int> ParabolaVertexFrame(const std::vector<int>& frames, const std::vector<double>& y,
                                       int h, int half_window);

// The paper's per-frame condition: true when some candidate's centroid is
// closer than b * (mean knee-ankle distance) to a found knee or ankle (b is
// FirstMovementOptions::leg_radius_factor). The mean is over the legs whose
// knee and ankle are both found; when neither is, fallback_radius_px is used
// (<= 0: no hit). False when no knee or ankle is found.
bool MotionAtLeg(const std::vector<MotionCandidate>& candidates,
                 const std::array<Eigen::Vector2d, 12>& px, const std::array<bool, 12>& valid,
                 double b, double fallback_radius_px);

// Runs the detector. candidates_per_frame[t] holds the FMO-C candidates of
// video frame t (as DetectMotionCandidates returns them, computed with
// FirstMovementFmocOptions()); `pitcher` is the pitcher's joints, whose fps
// scales the windows. Frames outside the series have no joints and are never
// hits. When a frame has no knee-ankle pair, the series' mean knee-ankle
// distance is the radius. Cost: O(candidates + frames). Throws
// lego::InputError on bad options, a bad series, or a candidate whose frame
// field is not its list index.
FirstMovementResult DetectFirstMovement(
    const std::vector<std::vector<MotionCandidate>>& candidates_per_frame,
    const BodyJointSeries& pitcher, const FirstMovementOptions& options);

}  // namespace lego
