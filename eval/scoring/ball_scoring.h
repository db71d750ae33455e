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
  void Check() const;
};

// One tracker output in one frame.
struct FrameDetection {
  int frame = 0;
  Eigen::Vector2d pixel{0, 0};
};

// Detection quality of one block against truth. Positives are frames where the
// pitch is in flight for the whole exposure and its centre is in the image.
// Precision counts every detection except those on the batted ball.
struct BallDetectionScore {
  int positives = 0;
  int detections = 0;
  int true_positives = 0;
  int false_positives_far = 0;        // ball visible, detection too far (FP1)
  int false_positives_invisible = 0;  // detection in a frame without a visible ball (FP2)
  int false_negatives = 0;
  int ignored_on_batted_ball = 0;  // on the ball after contact: neither TP nor FP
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
