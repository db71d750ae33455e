#include "eval/scoring/ball_scoring.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "tracker/core/input_error.h"

namespace lego {

void BallScoringOptions::Check() const {
  if (!(max_distance_px > 0)) throw InputError("max_distance_px", "expected a distance > 0 px");
  if (!(min_visible_share > 0 && min_visible_share <= 1)) {
    throw InputError("min_visible_share", "expected a share in (0, 1]");
  }
}

nlohmann::json BallDetectionScore::ToJson() const {
  return {{"positives", positives},
          {"detections", detections},
          {"true_positives", true_positives},
          {"false_positives_far", false_positives_far},
          {"false_positives_invisible", false_positives_invisible},
          {"false_negatives", false_negatives},
          {"ignored_on_batted_ball", ignored_on_batted_ball},
          {"ignored_on_hidden_ball", ignored_on_hidden_ball},
          {"ignored_off_flight", ignored_off_flight},
          {"ignored_at_image_edge", ignored_at_image_edge},
          {"precision", precision},
          {"recall", recall},
          {"f1", f1},
          {"rmse_px", rmse_px}};
}

double DistanceToSegment(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                         const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  if (len2 <= 0) return (p - a).norm();
  const double s = std::clamp((p - a).dot(ab) / len2, 0.0, 1.0);
  return (p - (a + s * ab)).norm();
}

namespace {

// Part of the ball's disk (its streak widened by its radius) lies inside the
// image. Truth files without an image size keep the centre rule.
bool DiskTouchesImage(const BallFrameTruth& f, const BlockTruth& truth) {
  if (!f.in_front || truth.width_px <= 0 || truth.height_px <= 0) return false;
  const Eigen::Vector2d lo = f.streak_start_px.cwiseMin(f.streak_end_px);
  const Eigen::Vector2d hi = f.streak_start_px.cwiseMax(f.streak_end_px);
  const double r = f.radius_px;
  return hi.x() + r >= 0 && lo.x() - r <= truth.width_px && hi.y() + r >= 0 &&
         lo.y() - r <= truth.height_px;
}

}  // namespace

BallDetectionScore ScoreBallDetections(const BlockTruth& truth,
                                       const std::vector<FrameDetection>& detections,
                                       const BallScoringOptions& options) {
  options.Check();
  BallDetectionScore score;
  auto is_positive = [&](const BallFrameTruth& f) {
    return f.in_flight && f.in_image && f.visible_share >= options.min_visible_share;
  };
  auto positive = [&](int frame) {
    if (frame < 0 || frame >= static_cast<int>(truth.frames.size())) return false;
    return is_positive(truth.frames[frame].ball);
  };
  for (const auto& f : truth.frames) score.positives += is_positive(f.ball) ? 1 : 0;

  std::set<int> matched_frames;
  double squared_error = 0;
  for (const auto& d : detections) {
    ++score.detections;
    if (!positive(d.frame)) {
      const bool in_range = d.frame >= 0 && d.frame < static_cast<int>(truth.frames.size());
      const BallFrameTruth* f = in_range ? &truth.frames[d.frame].ball : nullptr;
      const bool disk_in_image = f && (f->in_image || DiskTouchesImage(*f, truth));
      const bool on_ball =
          disk_in_image && DistanceToSegment(d.pixel, f->streak_start_px, f->streak_end_px) <=
                               options.max_distance_px + f->radius_px;
      if (!on_ball) {
        ++score.false_positives_invisible;
      } else if (f->batted) {
        // A batted ball is a real ball, but not the pitch.
        ++score.ignored_on_batted_ball;
      } else if (f->in_flight && !f->in_image) {
        ++score.ignored_at_image_edge;
      } else if (f->in_flight) {
        ++score.ignored_on_hidden_ball;
      } else {
        ++score.ignored_off_flight;
      }
      continue;
    }
    const BallFrameTruth& f = truth.frames[d.frame].ball;
    const double dist = DistanceToSegment(d.pixel, f.streak_start_px, f.streak_end_px);
    if (dist <= options.max_distance_px && !matched_frames.count(d.frame)) {
      ++score.true_positives;
      matched_frames.insert(d.frame);
      squared_error += dist * dist;
    } else {
      ++score.false_positives_far;
    }
  }
  score.false_negatives = score.positives - score.true_positives;
  const int counted = score.detections - score.ignored_on_batted_ball -
                      score.ignored_on_hidden_ball - score.ignored_off_flight -
                      score.ignored_at_image_edge;
  score.precision = counted ? double(score.true_positives) / counted : 0.0;
  score.recall = score.positives ? double(score.true_positives) / score.positives : 0.0;
  score.f1 = (score.precision + score.recall) > 0
                 ? 2 * score.precision * score.recall / (score.precision + score.recall)
                 : 0.0;
  score.rmse_px = score.true_positives ? std::sqrt(squared_error / score.true_positives) : 0.0;
  return score;
}

}  // namespace lego
