#include "tracker/ball/track_extension.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>

#include "tracker/core/median.h"
#include "tracker/core/option_check.h"

namespace lego {

void TrackExtensionOptions::Check() const {
  const OptionCheck require("TrackExtensionOptions");
  require.Expect(fit_points >= 2, "fit_points", ">= 2 expected", fit_points);
  require.Positive("gate_min_px", gate_min_px);
  require.NonNegative("gate_step_share", gate_step_share);
  require.Expect(max_area_ratio == 0 || (std::isfinite(max_area_ratio) && max_area_ratio >= 1),
                 "max_area_ratio", "0 (off) or finite and >= 1 expected", max_area_ratio);
  require.Expect(max_missing_frames >= 1, "max_missing_frames", ">= 1 expected",
                 max_missing_frames);
}

namespace {

using PointMap = std::map<int, BallObservation>;

// Position and velocity (px per frame) at `frame` of the least-squares
// polynomial through the fit_points track points nearest to it in time
// (earlier first on ties): quadratic with >= 5 points, else linear.
// False with fewer than 2 points.
bool PredictAt(const PointMap& points, int frame, int fit_points, Eigen::Vector2d* position,
               Eigen::Vector2d* velocity) {
  std::vector<const BallObservation*> chosen;
  auto after = points.lower_bound(frame);
  auto before = std::make_reverse_iterator(after);
  while (static_cast<int>(chosen.size()) < fit_points &&
         (before != points.rend() || after != points.end())) {
    const bool take_before =
        after == points.end() ||
        (before != points.rend() && frame - before->first <= after->first - frame);
    if (take_before) {
      chosen.push_back(&(before++)->second);
    } else {
      chosen.push_back(&(after++)->second);
    }
  }
  const int n = static_cast<int>(chosen.size());
  if (n < 2) return false;
  const int terms = n >= 5 ? 3 : 2;
  Eigen::MatrixXd a(n, terms);
  Eigen::MatrixXd b(n, 2);
  for (int i = 0; i < n; ++i) {
    const double dt = chosen[i]->frame - frame;
    a(i, 0) = 1;
    a(i, 1) = dt;
    if (terms == 3) a(i, 2) = dt * dt;
    b.row(i) = chosen[i]->pixel.transpose();
  }
  const Eigen::MatrixXd coef = a.colPivHouseholderQr().solve(b);
  *position = coef.row(0).transpose();
  *velocity = coef.row(1).transpose();
  return position->allFinite() && velocity->allFinite();
}

// What every added candidate must resemble: the track's own points.
struct TrackShape {
  double contrast = 0;        // mean contrast
  double median_area_px = 0;  // median area
};

TrackShape ShapeOf(const BallTrack2d& track) {
  TrackShape shape;
  shape.contrast = track.MeanContrast();
  std::vector<double> areas;
  for (const BallObservation& p : track.points) areas.push_back(p.area_px);
  shape.median_area_px = MedianInPlace(areas);  // track has >= 3 points
  return shape;
}

// Tries to add frame `frame`'s candidate nearest to the prediction. True
// when one was added.
bool TryAdd(PointMap& points, int frame,
            const std::vector<std::vector<MotionCandidate>>& candidates_per_frame,
            const TrackShape& shape, const TrackExtensionOptions& options,
            const GbcvOptions& gbcv) {
  if (frame < 0 || frame >= static_cast<int>(candidates_per_frame.size())) return false;
  Eigen::Vector2d predicted, velocity;
  if (!PredictAt(points, frame, options.fit_points, &predicted, &velocity)) return false;
  const double gate = std::max(options.gate_min_px, options.gate_step_share * velocity.norm());
  const MotionCandidate* best = nullptr;
  double best_distance = gate;
  for (const MotionCandidate& c : candidates_per_frame[frame]) {
    if (ContrastSignsConflict(shape.contrast, c.contrast, gbcv)) continue;
    if (options.max_area_ratio > 0 && c.area_px > options.max_area_ratio * shape.median_area_px) {
      continue;
    }
    const double d = (c.centroid - predicted).norm();
    if (d <= best_distance) {
      best_distance = d;
      best = &c;
    }
  }
  if (!best) return false;
  BallObservation obs;
  obs.frame = frame;
  obs.pixel = best->centroid;
  obs.confidence = 0;
  obs.box = best->box;
  obs.area_px = best->area_px;
  obs.contrast = best->contrast;
  obs.extended = true;
  points[frame] = obs;
  return true;
}

// Grows one end (step -1: before the first point, +1: after the last) until
// more than max_missing_frames frames in a row add nothing. Returns the points added.
int GrowEnd(PointMap& points, int step,
            const std::vector<std::vector<MotionCandidate>>& candidates_per_frame,
            const TrackShape& shape, const TrackExtensionOptions& options,
            const GbcvOptions& gbcv) {
  const int num_frames = static_cast<int>(candidates_per_frame.size());
  int added = 0, missing = 0;
  int frame = (step < 0 ? points.begin()->first : points.rbegin()->first) + step;
  for (; frame >= 0 && frame < num_frames && missing <= options.max_missing_frames; frame += step) {
    if (TryAdd(points, frame, candidates_per_frame, shape, options, gbcv)) {
      ++added;
      missing = 0;
    } else {
      ++missing;
    }
  }
  return added;
}

}  // namespace

BallTrack2d ExtendBallTrack(const BallTrack2d& track,
                            const std::vector<std::vector<MotionCandidate>>& candidates_per_frame,
                            const TrackExtensionOptions& options, const GbcvOptions& gbcv,
                            TrackExtensionStats* stats) {
  options.Check();
  TrackExtensionStats local;
  if (!options.enabled || track.points.size() < 3) {
    if (stats) *stats = local;
    return track;
  }
  PointMap points;
  for (const BallObservation& p : track.points) points[p.frame] = p;
  const TrackShape shape = ShapeOf(track);
  // Inner gaps first, where the prediction is an interpolation, then the ends.
  const int first = points.begin()->first, last = points.rbegin()->first;
  for (int frame = first + 1; frame < last; ++frame) {
    if (points.count(frame)) continue;
    if (TryAdd(points, frame, candidates_per_frame, shape, options, gbcv)) {
      ++local.filled_inner;
    }
  }
  local.added_before = GrowEnd(points, -1, candidates_per_frame, shape, options, gbcv);
  local.added_after = GrowEnd(points, +1, candidates_per_frame, shape, options, gbcv);
  BallTrack2d out;
  out.confidence = track.confidence;
  for (const auto& [frame, p] : points) out.points.push_back(p);
  if (stats) *stats = local;
  return out;
}

}  // namespace lego
