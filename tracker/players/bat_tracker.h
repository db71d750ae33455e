#pragma once

// Bat and glove boxes (paper appendix D.2, "Bat and glove AABB"). The object
// detector finds a still bat; once it swings and blurs, FMO-C takes over: in
// each frame the motion candidate whose box centre is closest to the last bat
// box, if closer than theta_max_dist, is the bat. Tip and base are the box's
// corner farthest from and nearest to the batter's wrists (the nearest corner
// is the base, the diagonally opposite one the tip). The glove is the
// detector's alone, linearly interpolated over the frames it is missed.

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "tracker/ball/fmoc.h"
#include "tracker/core/pose_types.h"
#include "tracker/players/body_joint_series.h"

namespace lego {

// Parameters of bat and glove tracking. The authors' numbers (score 0.6,
// theta_max_dist 2 bat lengths, merge gap 0.05 theta_max_dist = 0.1 bat
// lengths, FMO-C with k = 1 and min area 1000 px) except three defaults:
// the FMO-C area by the squared bat length (min_area_bat_lengths_sq), the
// motion region's base at the wrists (motion_base_at_wrists) and FMO-C's
// level floor (fmoc_min_level); scenes/profiles/paper.json turns them back.
struct BatTrackerOptions {
  // Detections scoring at least this (in [0, 1]) are used, bat and glove alike.
  // Lower starts tracking earlier but may start on a false bat (another
  // player's, a bat on the ground).
  double min_score = 0.6;
  // Category names of the detections used.
  std::string bat_category = "bat";
  std::string glove_category = "glove";

  // theta_max_dist = this (> 0) times the bat length, the largest box diagonal
  // among the clip's bat detections: a resolution-independent step limit.
  // Larger follows a faster swing through missed frames, but jumps to other
  // motion (the batter's body, the catcher) more readily.
  double max_dist_bat_lengths = 2;
  // Candidates whose boxes are at most this (>= 0) times the bat length apart
  // in both x and y are merged into one box first: FMO-C often splits the
  // blurred bat in two (the authors: 0.05 theta_max_dist = 0.1 bat lengths).
  // 0 merges only overlapping or touching boxes; larger also merges the bat
  // with the batter's moving arms or body, spoiling tip and base.
  double merge_gap_bat_lengths = 0.1;
  // A bat detection in a frame replaces the FMO-C search there (the authors'
  // code): the detector's box is tighter when it finds the bat. False trusts
  // FMO-C whenever a candidate is within reach, using detections only to
  // (re)start.
  bool prefer_detections = true;
  // Tracking pauses after this many consecutive frames without a bat (>= 0),
  // until the next detection; -1 never pauses (the authors'). Stops a lost
  // track from latching on to unrelated motion long after the swing.
  int max_lost_frames = -1;
  // The glove is interpolated only over gaps of at most this many frames
  // (>= 0); -1 always (the catcher's glove moves little). Frames before the
  // first and after the last glove detection have no glove.
  int glove_max_gap_frames = -1;

  // FMO-C's minimum area for the bat, in pixels at the reference image size
  // (>= 1): the bat's blur is large, so big components only. BatFmocOptions()
  // scales it by image area. The authors' 1000 px refer to their high-quality
  // clips, assumed 1920x1080 (the resolution the paper's timings quote).
  int min_area_px = 1000;
  int reference_width_px = 1920;
  int reference_height_px = 1080;
  // When > 0 and the clip has bat detections, FMO-C's minimum area is this
  // times the squared bat length instead (BatLengthPx; resolution and
  // distance independent): a swinging bat's motion region is about its
  // length times a few pixels of its width, so an image-area rule keeps it
  // only when the bat is large in the frame. 0 uses min_area_px scaled by
  // image area. Larger drops small bat regions, smaller admits arm and
  // body motion (the nearest candidate to the last bat is still taken).
  // How this default was chosen: docs/measurements.md, "min_area_bat_lengths_sq".
  double min_area_bat_lengths_sq = 0.01;
  // For a bat found by FMO-C, the base is the batter's wrists (the knob is
  // in the hands) rather than the box corner nearest them: the knob barely
  // moves, so a motion region covers the fast outer part of the bat only.
  // The tip stays the corner opposite the one nearest the wrists. False is
  // the paper's corners for both.
  bool motion_base_at_wrists = true;
  // FMO-C's floor on its adaptive level for the bat (FmocOptions::min_level,
  // in [0, 255)); 0 is the authors' (no floor).
  double fmoc_min_level = 5;

  // Throws lego::InputError naming the field and the broken constraint.
  void Check() const;
};

// FMO-C settings for bat candidates: FmocOptions' defaults (k = 1, jitter
// suppression over 2k + 1 = 3 frames, the authors' bat call site) with
// min_area_px = round(min_area_bat_lengths_sq * bat_length_px^2) when both
// are > 0, else round(options.min_area_px * image area / reference area); at
// least 1. Throws lego::InputError on bad options or an empty image size.
FmocOptions BatFmocOptions(const BatTrackerOptions& options, cv::Size image_size,
                           double bat_length_px = 0);

// The bat length in pixels: the largest box diagonal among the bat
// detections scoring >= min_score (0 without any).
double BatLengthPx(const std::vector<Detection>& detections, const BatTrackerOptions& options);

// The pixel box of an FMO-C component: from the centre of its leftmost /
// topmost pixel to the centre of its rightmost / bottommost pixel, so a thin
// segment's ends lie within half a pixel of two opposite corners.
PixelBox MotionCandidateBox(const MotionCandidate& candidate);

// Tip and base of a bat box given the wrists' point: base = the corner nearest
// `wrists`, tip = the diagonally opposite corner (for a segment whose nearer
// end lies toward the wrists, exactly its ends' corners).
struct BatEnds {
  Eigen::Vector2d tip_px = Eigen::Vector2d::Zero();
  Eigen::Vector2d base_px = Eigen::Vector2d::Zero();
};
BatEnds BatEndsFromBox(const PixelBox& box, const Eigen::Vector2d& wrists);

// One frame's bat.
struct BatObservation {
  int frame = 0;
  enum class Source { kDetector, kMotion };
  Source source = Source::kDetector;
  PixelBox box;
  // The detector's score; 0 for motion.
  double score = 0;
  // Tip and base, when a wrist of the batter is found in this frame (the mean
  // of both wrists when both are); for kMotion with motion_base_at_wrists the
  // base is that wrist point.
  std::optional<BatEnds> ends;
};

// The bat over a clip.
struct BatTrack {
  // Sorted by frame, at most one per frame.
  std::vector<BatObservation> points;
  // The bat length and theta_max_dist used, pixels (0 without detections).
  double bat_length_px = 0;
  double max_dist_px = 0;
};

// Tracks the bat over frames 0 .. candidates_per_frame.size() - 1 (the bat
// FMO-C candidates of each frame, computed with BatFmocOptions()). Starts at
// the first frame with a bat detection scoring >= min_score (the highest
// scoring one of a frame); from then on each frame takes its detection, else
// the (merged) candidate nearest the last bat box centre within
// theta_max_dist. Frames without a bat are absent. `batter` gives the wrists
// for tip and base (may be empty). Cost: O(candidates^2) per frame for the
// merge (a handful of large candidates). Throws lego::InputError on bad
// options, a bad series, or a candidate whose frame field is not its index.
BatTrack TrackBat(const std::vector<std::vector<MotionCandidate>>& candidates_per_frame,
                  const std::vector<Detection>& detections, const BodyJointSeries& batter,
                  const BatTrackerOptions& options);

// One frame's glove.
struct GloveObservation {
  int frame = 0;
  PixelBox box;
  Eigen::Vector2d centre_px = Eigen::Vector2d::Zero();
  // False for a detection, true for a frame filled in between two detections.
  bool interpolated = false;
};

// The glove in every frame from its first to its last detection (score >=
// min_score; the highest scoring one per frame), each box corner linearly
// interpolated between the nearest detected frames before and after, over
// gaps of at most glove_max_gap_frames. Sorted by frame. Throws
// lego::InputError on bad options.
std::vector<GloveObservation> TrackGlove(const std::vector<Detection>& detections,
                                         const BatTrackerOptions& options);

}  // namespace lego
