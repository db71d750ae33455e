#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <vector>

#include "sim/truth/truth.h"

namespace lego {

struct BallScoringOptions {
  // A detection is a true positive when it lies within this distance of the
  // true streak segment (WASB / TrackNet use 4 px on the ball centre).
  double max_distance_px = 4.0;
  // A frame is a positive only when at least this share of the ball is
  // visible (BallFrameTruth::visible_share, in (0, 1]): the field's metric
  // scores the ball where it can be seen (WASB: "the ball is visible").
  double min_visible_share = 0.5;
  void Check() const;
};

// One tracker output in one frame.
struct FrameDetection {
  int frame = 0;
  Eigen::Vector2d pixel{0, 0};
};

// Detection quality of one block against truth. Positives are frames where the
// pitch is in flight for the whole exposure, its centre is in the image and
// at least min_visible_share of it is visible. A detection within
// max_distance_px of the real ball in a frame that is not a positive counts
// neither way (the ignored_* counts): it is the ball, seen where it is, but
// not a frame of the visible flight. In such a frame only part of the ball
// may be seen (the rest hidden, or outside the image), and the centre of
// what is seen lies anywhere on the ball's disk: there the distance allowed
// is max_distance_px plus the ball's radius. Every other detection counts in
// precision.
struct BallDetectionScore {
  int positives = 0;
  int detections = 0;
  int true_positives = 0;
  int false_positives_far = 0;        // ball visible, detection too far (FP1)
  int false_positives_invisible = 0;  // detection in a frame without a visible ball (FP2)
  int false_negatives = 0;
  int ignored_on_batted_ball = 0;  // on the ball after contact: neither TP nor FP
  // On the pitch in flight while mostly hidden (behind the catcher, the
  // umpire, the batter): neither TP nor FP.
  int ignored_on_hidden_ball = 0;
  // On the ball in the image outside the flight: in the pitcher's hand in
  // the frames up to the release (its exposure straddles or precedes it), or
  // in the glove after the catch. Neither TP nor FP.
  int ignored_off_flight = 0;
  // On the pitch in flight whose centre is outside the image while part of
  // its disk is inside (it enters or leaves the view). Neither TP nor FP.
  int ignored_at_image_edge = 0;
  double precision = 0;
  double recall = 0;
  double f1 = 0;
  double rmse_px = 0;  // distance to the streak over the true positives
  nlohmann::json ToJson() const;
};

// Distance from p to the segment [a, b] (to a when a == b).
double DistanceToSegment(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                         const Eigen::Vector2d& b);

// Scores detections (at most one per frame; later duplicates count as false
// positives) against one block's truth.
BallDetectionScore ScoreBallDetections(const BlockTruth& truth,
                                       const std::vector<FrameDetection>& detections,
                                       const BallScoringOptions& options);

}  // namespace lego
