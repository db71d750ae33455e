#pragma once

// GBCV, the paper's graph-based voting of weak classifiers for the ball
// (appendix "Ball detection"): FMO-C candidates are graph nodes, an edge joins
// a candidate of frame t to one of frame t+1 whose centre is far enough away,
// and a path of three nodes is a ball triple when its step slopes and step
// lengths agree (confidence C above a threshold). Ball triples sharing two
// nodes chain into segments; segments separated by a short gap merge when
// their mean directions agree.

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "tracker/ball/fmoc.h"

namespace lego {

// Parameters of GBCV. The paper's values: min_dist 10 px, a1 = a2 = 1,
// threshold 1.8, merge slope tolerance 0.4; the rest, and the global search,
// are this project's (scenes/profiles/paper.json selects the authors' rule).
struct GbcvOptions {
  // How triples become tracks. kGlobal: every segment is the longest chain
  // of ball triples among the unused candidates (dynamic programming), gaps
  // merged by direction and step, and pitch selection chooses among all the
  // tracks (TrackAllBallCandidates). kOnline: the authors' frame-by-frame
  // greedy growth and segment rule, one trajectory (gbcv_online.h). Online
  // commits to the best-looking triple as soon as one appears: a clutter
  // triple seen first (the pitcher's arm) blocks the ball until it ends, and
  // a segment that starts on clutter sets the direction later segments must
  // agree with.
  enum class Method { kGlobal, kOnline };
  Method method = Method::kGlobal;
  // Edge t -> t+1 only when the centres are more than min_dist_px apart (>= 0):
  // the ball's minimum image speed. Higher prunes slow clutter (players) and
  // work, but loses a ball that is slow in the image (e.g. flying toward the
  // camera).
  double min_dist_px = 10;
  // ... and at most max_dist_px apart (> min_dist_px, finite): the ball's
  // maximum image speed. Bounds the work on cluttered frames; too small loses
  // a fast ball. The default 1e6 px is no maximum (the paper's); with a
  // calibrated camera `track` derives one from the view
  // (view_defaults.max_step_factor).
  double max_dist_px = 1e6;
  // a1 >= 0: weight of S_slopes = 1 - |u1 - u2| / 2 (u = unit step directions),
  // 1 for equal directions, 0 for opposite ones.
  double slope_weight = 1;
  // a2 >= 0: weight of S_distances = min(d1 / d2, d2 / d1) of the step lengths.
  double distance_weight = 1;
  // A triple is ball when C = a1 S_slopes + a2 S_distances > this (finite,
  // >= 0; at a1 + a2, the largest C, or above no triple passes and no ball is
  // found: allowed, so that a sweep may reach the end of its range, and
  // `track` warns). With a1 = a2 = 1, 1.8 allows e.g. a
  // 23 deg turn at equal steps or a 0.8 step ratio at equal directions; lower
  // admits curved or accelerating clutter, higher loses a ball whose image
  // velocity changes (perspective, break, noisy centroids).
  double confidence_threshold = 1.8;
  // Gap merge: the two segments' mean unit directions, and the old segment's
  // direction and the jump across the gap, must differ by less than this
  // (Euclidean distance of unit vectors, in (0, 2]; 0.4 is about 23 deg).
  double merge_slope_tolerance = 0.4;
  // Gap merge: the per-frame step across the gap and the new segment's mean
  // step must each be within this ratio of the old segment's mean step
  // (min(r, 1/r) >= this, in [0, 1]). 0 disables the check.
  double merge_min_step_ratio = 0.5;
  // Gap merge: at most this many frames without a point between the end of
  // one segment and the start of the next (>= 0).
  int max_gap_frames = 5;
  // Edges join only candidates whose FMO-C contrast has the same sign, unless
  // one of them is within contrast_sign_margin grey levels of zero. A ball
  // and its shadow run along nearly the same image line (from behind the
  // plate they overlap for dozens of frames), and without this gate the
  // longest chain alternates between them, so neither is found whole. A real
  // object keeps its sign while its background does; a ball that passes from
  // dark stands to a brighter sky splits into two segments at the change,
  // which the gap merge (not gated) joins again. Off is the paper's rule.
  bool split_by_contrast_sign = true;
  // Contrasts within this many grey levels of zero (>= 0) count as either
  // sign: a ball over a background of its own brightness flickers around 0.
  double contrast_sign_margin = 4;
  // Tracks with fewer points than this are dropped (>= 3, one ball triple).
  int min_track_length = 3;

  // Throws lego::InputError naming the field and the broken constraint.
  void Check() const;
};

// One ball position on a track.
struct BallObservation {
  int frame = 0;
  // The candidate's centroid (pixels, origin at the top-left pixel centre).
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();
  // Mean confidence C of the track's ball triples that contain this point.
  double confidence = 0;
  // The candidate's bounding box and area, as FMO-C gave them.
  cv::Rect box;
  int area_px = 0;
  double contrast = 0;  // MotionCandidate::contrast
  // Added by ExtendBallTrack (track_extension.h) on the track's predicted
  // path, not by a ball triple; its confidence is 0.
  bool extended = false;
};

// A 2D ball track.
struct BallTrack2d {
  // Sorted by frame, at most one per frame; frames missing in gaps are absent
  // (not interpolated).
  std::vector<BallObservation> points;
  // Mean confidence C over all the track's ball triples; 0 for an empty track.
  double confidence = 0;
  // Mean of the points' contrast (> 0: brighter than the background).
  double MeanContrast() const;
};

// S_slopes of two step vectors: 1 - |u1 - u2| / 2 with u = v / |v|, in [0, 1];
// 0 when either step is zero.
double SlopeSimilarity(const Eigen::Vector2d& step1, const Eigen::Vector2d& step2);

// S_distances = min(d1 / d2, d2 / d1), in [0, 1]; 0 when either is <= 0.
double DistanceSimilarity(double d1, double d2);

// True when options.split_by_contrast_sign and the two FMO-C contrasts have
// opposite signs, both more than contrast_sign_margin from zero: such
// candidates are never joined (GbcvOptions::split_by_contrast_sign).
bool ContrastSignsConflict(double contrast_a, double contrast_b, const GbcvOptions& options);

// C of the path p0 -> p1 -> p2 (consecutive frames):
// slope_weight * S_slopes(p1 - p0, p2 - p1) + distance_weight *
// S_distances(|p1 - p0|, |p2 - p1|). Does not apply the edge distance limits.
double TripleConfidence(const Eigen::Vector2d& p0, const Eigen::Vector2d& p1,
                        const Eigen::Vector2d& p2, const GbcvOptions& options);

// Throws lego::InputError("<caller>: candidates_per_frame[t][j].frame", ...)
// for the first candidate whose frame field is not its list index t.
void CheckCandidateFrames(const std::vector<std::vector<MotionCandidate>>& candidates_per_frame,
                          const std::string& caller);

// All ball tracks, best first (most points, then highest confidence). No
// candidate is used by two tracks. candidates_per_frame[t] holds frame t's
// candidates (as DetectMotionCandidates returns them). Each segment is the
// longest (then most confident) chain of ball triples among the unused
// candidates, found globally by dynamic programming, so where a track could
// continue to several candidates it takes the most confident continuation.
// Throws lego::InputError on bad options or a candidate whose frame field is
// not its list index.
std::vector<BallTrack2d> TrackAllBallCandidates(
    const std::vector<std::vector<MotionCandidate>>& candidates_per_frame,
    const GbcvOptions& options);

// The best ball track (TrackAllBallCandidates().front()), or an empty track
// when there is none.
BallTrack2d TrackBall(const std::vector<std::vector<MotionCandidate>>& candidates_per_frame,
                      const GbcvOptions& options);

}  // namespace lego
