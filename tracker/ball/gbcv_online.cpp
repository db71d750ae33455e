#include "tracker/ball/gbcv_online.h"

#include <algorithm>
#include <set>

namespace lego {
namespace {

// The segment being grown: candidates in consecutive frames and the C of
// each triple (triple_confidence[i] belongs to nodes i, i+1, i+2).
struct OpenSegment {
  std::vector<const MotionCandidate*> nodes;
  std::vector<double> triple_confidence;
  bool empty() const { return nodes.empty(); }
};

bool EdgeAllowed(const MotionCandidate& a, const MotionCandidate& b, const GbcvOptions& options) {
  const double d = (b.centroid - a.centroid).norm();
  return d > options.min_dist_px && d <= options.max_dist_px &&
         !ContrastSignsConflict(a.contrast, b.contrast, options);
}

// Mean of the unit step directions of consecutive nodes (zero steps, which
// EdgeAllowed excludes, would not count).
Eigen::Vector2d SumOfStepDirections(const std::vector<const MotionCandidate*>& nodes, int* steps) {
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  *steps = 0;
  for (size_t i = 1; i < nodes.size(); ++i) {
    const Eigen::Vector2d s = nodes[i]->centroid - nodes[i - 1]->centroid;
    if (s.norm() > 0) {
      sum += s.normalized();
      ++*steps;
    }
  }
  return sum;
}

class OnlineTrajectory {
 public:
  explicit OnlineTrajectory(const GbcvOptions& options) : options_(options) {}

  // Ends `segment`: appended when its mean direction agrees with the
  // trajectory's (always when the trajectory is still empty).
  void Close(const OpenSegment& segment) {
    int steps = 0;
    const Eigen::Vector2d sum = SumOfStepDirections(segment.nodes, &steps);
    if (steps == 0) return;
    if (direction_steps_ > 0) {
      const Eigen::Vector2d mean_segment = sum / steps;
      const Eigen::Vector2d mean_trajectory = direction_sum_ / direction_steps_;
      if (!((mean_segment - mean_trajectory).norm() < options_.merge_slope_tolerance)) return;
    }
    direction_sum_ += sum;
    direction_steps_ += steps;
    const int n = static_cast<int>(segment.nodes.size());
    for (int i = 0; i < n; ++i) {
      const MotionCandidate& c = *segment.nodes[i];
      if (frames_.count(c.frame)) continue;
      double sum_c = 0;
      int count = 0;
      for (int j = std::max(0, i - 2); j <= std::min(i, n - 3); ++j) {
        sum_c += segment.triple_confidence[j];
        ++count;
      }
      BallObservation obs;
      obs.frame = c.frame;
      obs.pixel = c.centroid;
      obs.confidence = count ? sum_c / count : 0.0;
      obs.box = c.box;
      obs.area_px = c.area_px;
      obs.contrast = c.contrast;
      points_.push_back(obs);
      frames_.insert(c.frame);
    }
    for (double c : segment.triple_confidence) {
      confidence_sum_ += c;
      ++triples_;
    }
  }

  BallTrack2d Result() const {
    BallTrack2d track;
    if (static_cast<int>(points_.size()) < options_.min_track_length) return track;
    track.points = points_;
    std::sort(track.points.begin(), track.points.end(),
              [](const BallObservation& a, const BallObservation& b) { return a.frame < b.frame; });
    track.confidence = triples_ ? confidence_sum_ / triples_ : 0.0;
    return track;
  }

 private:
  const GbcvOptions& options_;
  std::vector<BallObservation> points_;
  std::set<int> frames_;
  Eigen::Vector2d direction_sum_ = Eigen::Vector2d::Zero();
  int direction_steps_ = 0;
  double confidence_sum_ = 0;
  int triples_ = 0;
};

// The best ball triple over frames t-2, t-1, t (C above the threshold), or
// an empty segment.
OpenSegment BestTriple(const std::vector<std::vector<MotionCandidate>>& cands, int t,
                       const GbcvOptions& options) {
  OpenSegment best;
  double best_c = options.confidence_threshold;
  for (const MotionCandidate& a : cands[t - 2]) {
    for (const MotionCandidate& b : cands[t - 1]) {
      if (!EdgeAllowed(a, b, options)) continue;
      for (const MotionCandidate& c : cands[t]) {
        if (!EdgeAllowed(b, c, options)) continue;
        const double conf = TripleConfidence(a.centroid, b.centroid, c.centroid, options);
        if (conf > best_c) {
          best_c = conf;
          best.nodes = {&a, &b, &c};
          best.triple_confidence = {conf};
        }
      }
    }
  }
  return best;
}

}  // namespace

BallTrack2d TrackBallOnline(const std::vector<std::vector<MotionCandidate>>& candidates_per_frame,
                            const GbcvOptions& options) {
  options.Check();
  CheckCandidateFrames(candidates_per_frame, "TrackBallOnline");
  const int num_frames = static_cast<int>(candidates_per_frame.size());
  OnlineTrajectory trajectory(options);
  OpenSegment segment;
  for (int t = 2; t < num_frames; ++t) {
    if (!segment.empty()) {
      const MotionCandidate& prev = *segment.nodes[segment.nodes.size() - 2];
      const MotionCandidate& last = *segment.nodes.back();
      const MotionCandidate* child = nullptr;
      double child_c = options.confidence_threshold;
      for (const MotionCandidate& c : candidates_per_frame[t]) {
        if (!EdgeAllowed(last, c, options)) continue;
        const double conf = TripleConfidence(prev.centroid, last.centroid, c.centroid, options);
        if (conf > child_c) {
          child_c = conf;
          child = &c;
        }
      }
      if (child) {
        segment.nodes.push_back(child);
        segment.triple_confidence.push_back(child_c);
        continue;
      }
      trajectory.Close(segment);
      segment = OpenSegment();
    }
    segment = BestTriple(candidates_per_frame, t, options);
  }
  if (!segment.empty()) trajectory.Close(segment);
  return trajectory.Result();
}

}  // namespace lego
