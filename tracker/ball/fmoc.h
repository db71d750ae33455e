#pragma once

// FMO-C, the paper's fast-moving-object candidate detector (appendix "Fast
// Moving Object Candidate detection"): three grey frames t-k, t, t+k, their
// thresholded absolute differences combined as
//   D^t = d(t-k, t) AND d(t, t+k) AND NOT d(t-k, t+k),
// jitter suppression F^t = D^t minus the union of the previous m D images, and
// connected components of F^t with at least a minimum area.

#include <Eigen/Core>
#include <deque>
#include <opencv2/core.hpp>
#include <optional>
#include <vector>

namespace lego {

// Parameters of FMO-C. The defaults follow the paper's authors' code at the
// ball-speed call site (k = 1, mean + 3 sqrt(std), jitter over 2k + 1 = 3
// frames, area 20) except for the floor min_level = 5 (the authors': none)
// and centroids as positions (the authors': box centres). With a calibrated
// camera `track` replaces k, jitter_frames, min_area_px and min_level by
// values derived from the view (tracker/pipeline/view_defaults.h).
struct FmocOptions {
  // Frame step k >= 1 (speed sensitivity). The detector compares frames t-k, t,
  // t+k, so an object is found when it moves more than about its own size in k
  // frames: larger k finds slower motion (the paper uses k = 1 for the ball and
  // k = 3 for the pitcher's leg) but delays output by k frames and lets more
  // slow clutter (players, crowd) through.
  int k = 1;

  // How each absolute-difference image is turned into a binary mask.
  enum class Threshold {
    // level = mean + threshold_n * sqrt(std) of the difference image: the
    // authors' code (a quirk: sqrt makes the level only weakly depend on the
    // noise spread). Adapts to global brightness changes.
    kMeanPlusSqrtStd,
    // level = mean + threshold_n * std: the textbook adaptive rule; rises faster
    // with noise, so it misses faint objects in noisy video.
    kMeanPlusStd,
    // level = fixed_level grey levels: predictable, but blind to exposure and
    // noise changes across videos.
    kFixed,
  };
  Threshold threshold = Threshold::kMeanPlusSqrtStd;
  // n of the adaptive rules (> 0). Higher: fewer noise pixels, fainter objects lost.
  double threshold_n = 3;
  // Level of Threshold::kFixed in grey levels, in [0, 255).
  double fixed_level = 15;
  // Floor on every level in grey levels, in [0, 255): without it a perfectly
  // static, noiseless video (std = 0) thresholds at its mean and flags any
  // one-level flicker (compression, rounding). 5 is about twice the per-pixel
  // noise of a compressed broadcast frame; raise it for noisy footage, lower it
  // for faint, low-contrast balls.
  double min_level = 5;
  // The paper's rule keeps a pixel only where frames t-k and t+k agree
  // (NOT d(t-k, t+k)): the ball is in neither. Where something moves behind
  // the ball (right after the release, the pitcher's arm and body behind it as
  // seen from the plate) t-k and t+k disagree and the ball is erased. With
  // this, a pixel is also kept when I_t differs from both I_{t-k} and I_{t+k}
  // by more than they differ from each other plus the level of d(t-k, t+k):
  // it stands out from a background that changes more slowly. It only adds
  // pixels to the paper's D; on a textured moving body it adds a few
  // speckles (the differences of random texture rarely order that way by a
  // whole level), but joins more of the bat and the batter's body into the
  // graph: from beside the batter the swing then outgrew the pitch. False is
  // the paper's rule; FmocFrame::path_candidates always use it.
  bool relative_outer_test = false;
  // m >= 0: pixels set in any of the previous m D images are removed
  // (F = D - union(D^{t-m..t-1})). Suppresses camera shake, whose differences
  // recur at the same edges, but also erases any object that moves less than
  // its own size per frame over m frames; 0 turns suppression off. The
  // authors' code uses 2k + 1.
  int jitter_frames = 3;
  // Grows the union of the previous m D images by this many pixels (a square
  // (2r+1)^2 dilation, r >= 0) before removing it. The paper's rule (r = 0)
  // only removes shake differences that recur on exactly the same pixels;
  // random 2D shake of s px moves them by up to s px, so r = s removes far
  // more of it (2.5x fewer shake candidates in fmoc_test). But the grown set
  // also eats into the ball wherever shake edges surround it: on a densely
  // textured, shaking background r = 1 lost the ball in over half the frames
  // that r = 0 kept. Also erases anything that moved less than its size plus r
  // per frame. Use it only for shaky footage over plain backgrounds.
  int jitter_dilation_px = 0;
  // Minimum connected-component area in pixels (>= 1), 8-connectivity. The
  // authors use 20 at the ball-speed call site, 40-50 for first movement, 1000
  // for the bat and 400 as their generic default. Too small admits noise
  // specks; too large loses a small or distant ball.
  int min_area_px = 20;
  // Where a candidate (a graph node for GBCV) is placed: the mean of its
  // pixels, or the centre of its bounding box (the authors' code). The
  // centroid follows the mass of a blob whose outline is ragged (a streak
  // cut by the three-frame rule, a ball half over a matching background);
  // the box centre moves with the outermost pixels, so one noise pixel at an
  // end shifts it by half a pixel.
  enum class NodePosition { kCentroid, kBoxCentre };
  // The centroid is the default: on 20 fresh plays at 30 and 120 fps the
  // box centre gave a ball F1 higher by 0.002-0.018 and a 3D speed error
  // lower by up to 0.02 mph, but a single-camera plane speed error from
  // behind the plate of 10.2 mph against 5.3 (30 fps) and 12.1 against 8.5
  // (120 fps), and one more false point from first base at 30 fps (F1 0.923
  // against 0.960 on the default play; docs/cli.md, "The paper profile").
  NodePosition node_position = NodePosition::kCentroid;

  // Throws lego::InputError naming the field and the broken constraint.
  void Check() const;
};

// One connected component of F^t.
struct MotionCandidate {
  int frame = 0;
  // Axis-aligned bounding box of the component's pixels.
  cv::Rect box;
  // Mean of the component's pixel coordinates (with FmocOptions::node_position
  // kBoxCentre: its bounding box's centre); origin at the centre of the
  // top-left pixel, x right, y down.
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
  // Number of pixels in the component (>= FmocOptions::min_area_px).
  int area_px = 0;
  // Mean over the component's pixels of I_t - (I_{t-k} + I_{t+k}) / 2, grey
  // levels: > 0 for an object brighter than what it passes over (a white ball
  // on grass or dirt), < 0 for a darker one (the ball's shadow on the ground,
  // which moves with it and is often the larger, stronger blob).
  double contrast = 0;
};

// The candidates of one frame, as emitted by FmocDetector::Push.
struct FmocFrame {
  int frame = 0;
  // Empty for frames t < k (no frame t-k exists).
  std::vector<MotionCandidate> candidates;
  // The candidates of a search that already knows where the ball should be
  // (ExtendBallTrack), when the detector was asked for them
  // (FmocDetector::keep_path_candidates); else empty: the components of D^t
  // with the relative outer test on (see relative_outer_test) and without
  // jitter suppression. Both erase the ball where something moves behind or
  // just before it (right after the release, the pitcher's arm passes where
  // the ball is next); along a predicted path the clutter they would remove
  // elsewhere does not matter.
  std::vector<MotionCandidate> path_candidates;
};

// Streaming FMO-C over frames pushed in order (the first pushed frame is frame
// 0). Holds the last 2k + 1 frames and the last m D images; results never
// depend on how the video is chunked.
class FmocDetector {
 public:
  // Throws lego::InputError when options.Check() fails.
  explicit FmocDetector(const FmocOptions& options);

  // Also emit FmocFrame::path_candidates (two more difference images and one
  // more connected-components pass per frame).
  void keep_path_candidates(bool keep) { keep_path_candidates_ = keep; }

  // Adds frame n (CV_8UC1, the same size as the first frame; copied, so the
  // caller may reuse its buffer). Once n >= k, returns the result of frame
  // n - k, which is now final; returns nullopt for n < k. Every frame except
  // the last k pushed is thus emitted exactly once, in order. Throws
  // lego::InputError on an empty, non-CV_8UC1 or differently sized frame.
  std::optional<FmocFrame> Push(const cv::Mat& grey_u8);

  // Number of frames pushed so far.
  int frames_pushed() const { return frames_pushed_; }

  // F^t (CV_8UC1, 0 or 255) of the frame last emitted with candidates; empty
  // before the first such frame. Useful for debugging and drawing.
  const cv::Mat& last_motion_mask() const { return last_motion_mask_; }

  const FmocOptions& options() const { return options_; }

 private:
  // The threshold level of a difference image (the adaptive rule or the
  // fixed level, never below min_level).
  double Level(const cv::Mat& diff) const;
  // Thresholded |a - b| as a 0/255 mask.
  cv::Mat ThresholdedDifference(const cv::Mat& a, const cv::Mat& b) const;
  // The pixels kept by the outer test, from one |I_{t-k} - I_{t+k}| and its
  // level: `absolute` = NOT d(t-k, t+k) (the paper); `relative` = absolute
  // OR standing out from both neighbours (relative_outer_test), computed only
  // when `want_relative`. Fresh buffers.
  struct OuterKeep {
    cv::Mat absolute, relative;
  };
  OuterKeep OuterTest(const cv::Mat& before, const cv::Mat& now, const cv::Mat& after,
                      bool want_relative) const;

  FmocOptions options_;
  int frames_pushed_ = 0;
  cv::Size size_;
  // The last up to 2k + 1 frames; frames_.back() is frame frames_pushed_ - 1.
  std::deque<cv::Mat> frames_;
  // d(s, s + k) for the last up to k + 1 values of s, newest (s = n - k) at the back.
  std::deque<cv::Mat> pair_masks_;
  // The last up to m D images, newest at the back.
  std::deque<cv::Mat> past_d_;
  cv::Mat last_motion_mask_;
  bool keep_path_candidates_ = false;
};

// Runs FmocDetector over a whole clip: result[t] holds frame t's candidates;
// empty for the first and last k frames (no t-k or t+k). With
// `path_candidates`, (*path_candidates)[t] receives frame t's
// FmocFrame::path_candidates. Throws lego::InputError on bad options or frames,
// as FmocDetector does.
std::vector<std::vector<MotionCandidate>> DetectMotionCandidates(
    const std::vector<cv::Mat>& grey_frames, const FmocOptions& options,
    std::vector<std::vector<MotionCandidate>>* path_candidates = nullptr);

}  // namespace lego
