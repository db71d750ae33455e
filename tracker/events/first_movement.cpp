#include "tracker/events/first_movement.h"

#include <fmt/format.h>

#include <Eigen/LU>
#include <cmath>
#include <limits>
#include <string>

#include "tracker/core/input_error.h"
#include "tracker/core/option_check.h"

namespace lego {

namespace {

constexpr int kKnees[2] = {BodyJointSlot(CocoJoint::kRightKnee),
                           BodyJointSlot(CocoJoint::kLeftKnee)};
constexpr int kAnkles[2] = {BodyJointSlot(CocoJoint::kRightAnkle),
                            BodyJointSlot(CocoJoint::kLeftAnkle)};

// Mean knee-ankle distance over the legs with both joints found; nullopt when
// neither leg has both.
std::optional<double> KneeAnkleDistance(const std::array<Eigen::Vector2d, 12>& px,
                                        const std::array<bool, 12>& valid) {
  double sum = 0;
  int n = 0;
  for (int s = 0; s < 2; ++s) {
    if (valid[kKnees[s]] && valid[kAnkles[s]]) {
      sum += (px[kKnees[s]] - px[kAnkles[s]]).norm();
      ++n;
    }
  }
  if (n == 0) return std::nullopt;
  return sum / n;
}

}  // namespace

void FirstMovementOptions::Check() const {
  const OptionCheck require("FirstMovementOptions");
  fmoc.Check();
  require(std::isfinite(leg_radius_factor) && leg_radius_factor > 0, "leg_radius_factor",
          fmt::format("finite and > 0, got {:f}", leg_radius_factor));
  require(theta_min_length >= 1, "theta_min_length", fmt::format(">= 1, got {}", theta_min_length));
  require(theta_max_apart >= theta_min_length, "theta_max_apart",
          fmt::format(">= theta_min_length ({}), got {}", theta_min_length, theta_max_apart));
  require(refine_half_window >= 0, "refine_half_window",
          fmt::format(">= 0, got {}", refine_half_window));
  require(peak_fit_half_window >= 0, "peak_fit_half_window",
          fmt::format(">= 0, got {}", peak_fit_half_window));
  require(leg_height == LegHeight::kMeanOfBothLegs || leg_height == LegHeight::kHigherLeg,
          "leg_height", "one of kMeanOfBothLegs, kHigherLeg");
  require(std::isfinite(reference_fps) && reference_fps > 0, "reference_fps",
          fmt::format("finite and > 0, got {:f}", reference_fps));
}

FmocOptions FirstMovementFmocOptions(const FirstMovementOptions& options, double fps) {
  options.Check();
  if (!std::isfinite(fps) || fps <= 0) {
    throw InputError("FirstMovementFmocOptions(fps)",
                     fmt::format("must be finite and > 0, got {:f}", fps));
  }
  FmocOptions out = options.fmoc;
  out.k = ScaleFrameCount(options.fmoc.k, fps, options.reference_fps, 1);
  return out;
}

std::optional<int> ParabolaVertexFrame(const std::vector<int>& frames, const std::vector<double>& y,
                                       int h, int half_window) {
  // Normal equations of y = a u^2 + b u + c, u = f - h (centred: well conditioned).
  Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
  Eigen::Vector3d aty = Eigen::Vector3d::Zero();
  int n = 0;
  for (size_t i = 0; i < frames.size() && i < y.size(); ++i) {
    const int u = frames[i] - h;
    if (std::abs(u) > half_window || !std::isfinite(y[i])) continue;
    const Eigen::Vector3d row(double(u) * u, u, 1.0);
    ata += row * row.transpose();
    aty += row * y[i];
    ++n;
  }
  if (n < 3) return std::nullopt;
  Eigen::FullPivLU<Eigen::Matrix3d> lu(ata);
  if (lu.rank() < 3) return std::nullopt;
  const Eigen::Vector3d abc = lu.solve(aty);
  if (!(abc[0] > 0)) return std::nullopt;
  const double vertex = -abc[1] / (2 * abc[0]);
  if (!(std::abs(vertex) <= half_window)) return std::nullopt;
  return h + static_cast<int>(std::lround(vertex));
}

bool MotionAtLeg(const std::vector<MotionCandidate>& candidates,
                 const std::array<Eigen::Vector2d, 12>& px, const std::array<bool, 12>& valid,
                 double b, double fallback_radius_px) {
  if (candidates.empty()) return false;
  const std::optional<double> d = KneeAnkleDistance(px, valid);
  const double radius = b * (d ? *d : fallback_radius_px);
  if (!(radius > 0)) return false;
  const double r2 = radius * radius;
  for (const MotionCandidate& c : candidates) {
    for (int s = 0; s < 2; ++s) {
      for (int j : {kKnees[s], kAnkles[s]}) {
        if (valid[j] && (c.centroid - px[j]).squaredNorm() < r2) return true;
      }
    }
  }
  return false;
}

namespace {

// Every candidate of candidates_per_frame[t] must be of frame t.
void CheckCandidateFrames(const std::vector<std::vector<MotionCandidate>>& candidates_per_frame) {
  for (size_t t = 0; t < candidates_per_frame.size(); ++t) {
    for (const MotionCandidate& c : candidates_per_frame[t]) {
      if (c.frame != static_cast<int>(t)) {
        throw InputError(fmt::format("DetectFirstMovement(candidates_per_frame[{}])", t),
                         fmt::format("expected candidates of frame {}, got frame {}", t, c.frame));
      }
    }
  }
}

// The series' mean knee-ankle distance, the radius of frames lacking a pair
// (0 when no frame has one).
double MeanKneeAnkleDistance(const BodyJointSeries& pitcher) {
  double distance_sum = 0;
  int distance_n = 0;
  for (size_t i = 0; i < pitcher.px.size(); ++i) {
    if (auto d = KneeAnkleDistance(pitcher.px[i], pitcher.valid[i])) {
      distance_sum += *d;
      ++distance_n;
    }
  }
  return distance_n > 0 ? distance_sum / distance_n : 0;
}

// The earliest run: hits j .. j + L - 1 with hit[j + L - 1] - hit[j] <
// max_apart (the authors' streaming rule, which fires at the first such
// completed run; completion times grow with j, so it is the smallest j).
void FindEarliestRun(FirstMovementResult* result) {
  const int L = result->min_length_frames;
  const auto& hits = result->hit_frames;
  for (size_t j = 0; j + L <= hits.size(); ++j) {
    if (hits[j + L - 1] - hits[j] < result->max_apart_frames) {
      result->run_first_frame = hits[j];
      result->run_last_frame = hits[j + L - 1];
      break;
    }
  }
}

// The frame of the highest leg within refine_half_window_frames of the run's
// start, following a leg still rising beyond either edge of the window.
std::optional<int> HighestLegNearRun(const BodyJointSeries& pitcher,
                                     const FirstMovementOptions& options,
                                     const FirstMovementResult& result) {
  const int n = *result.run_first_frame, p = result.refine_half_window_frames;
  double best = std::numeric_limits<double>::infinity();
  // Highest leg in [lo, hi] below `best` (ties: earliest); updates best.
  auto search = [&](int lo, int hi) {
    std::optional<int> found;
    for (int f = lo; f <= hi; ++f) {
      const int i = SeriesIndex(pitcher, f);
      if (i < 0) continue;
      const std::optional<double> y = LegHeightY(pitcher, i, options.leg_height);
      if (y && *y < best) {
        best = *y;
        found = f;
      }
    }
    return found;
  };
  std::optional<int> refined = search(n - p, n + p);
  if (refined && options.follow_rising_leg && p > 0) {
    // Beyond the upper edge while the best sits at it, then the lower edge.
    int edge = n + p;
    while (*refined == edge) {
      const std::optional<int> beyond = search(edge + 1, edge + p);
      if (!beyond) break;
      refined = beyond;
      edge += p;
      if (*beyond != edge) break;
    }
    edge = n - p;
    while (*refined == edge) {
      const std::optional<int> before = search(edge - p, edge - 1);
      if (!before) break;
      refined = before;
      edge -= p;
      if (*before != edge) break;
    }
  }
  return refined;
}

// The vertex of a parabola fitted to the leg heights within
// peak_fit_half_window_frames of `highest`; nullopt when there is none.
std::optional<int> LegPeakVertex(const BodyJointSeries& pitcher,
                                 const FirstMovementOptions& options, int highest, int w) {
  std::vector<int> frames;
  std::vector<double> heights;
  for (int f = highest - w; f <= highest + w; ++f) {
    const int i = SeriesIndex(pitcher, f);
    if (i < 0) continue;
    if (const std::optional<double> y = LegHeightY(pitcher, i, options.leg_height)) {
      frames.push_back(f);
      heights.push_back(*y);
    }
  }
  return ParabolaVertexFrame(frames, heights, highest, w);
}

}  // namespace

FirstMovementResult DetectFirstMovement(
    const std::vector<std::vector<MotionCandidate>>& candidates_per_frame,
    const BodyJointSeries& pitcher, const FirstMovementOptions& options) {
  options.Check();
  CheckBodyJointSeries(pitcher, "DetectFirstMovement(pitcher)");
  CheckCandidateFrames(candidates_per_frame);

  FirstMovementResult result;
  const double fps = pitcher.fps, ref = options.reference_fps;
  result.min_length_frames = ScaleFrameCount(options.theta_min_length, fps, ref, 1);
  result.max_apart_frames =
      std::max(result.min_length_frames, ScaleFrameCount(options.theta_max_apart, fps, ref, 1));
  result.refine_half_window_frames = ScaleFrameCount(options.refine_half_window, fps, ref, 0);
  result.peak_fit_half_window_frames = ScaleFrameCount(options.peak_fit_half_window, fps, ref, 0);

  const double fallback = MeanKneeAnkleDistance(pitcher);
  for (size_t t = 0; t < candidates_per_frame.size(); ++t) {
    const int i = SeriesIndex(pitcher, static_cast<int>(t));
    if (i < 0) continue;
    if (MotionAtLeg(candidates_per_frame[t], pitcher.px[i], pitcher.valid[i],
                    options.leg_radius_factor, fallback)) {
      result.hit_frames.push_back(static_cast<int>(t));
    }
  }

  FindEarliestRun(&result);
  if (!result.run_first_frame) return result;
  result.frame = result.run_first_frame;
  if (!options.refine) return result;

  result.refined_frame = HighestLegNearRun(pitcher, options, result);
  result.highest_leg_frame = result.refined_frame;
  const int w = result.peak_fit_half_window_frames;
  if (result.refined_frame && w > 0) {
    if (const auto vertex = LegPeakVertex(pitcher, options, *result.refined_frame, w)) {
      result.refined_frame = vertex;
    }
  }
  if (result.refined_frame) result.frame = result.refined_frame;
  return result;
}

}  // namespace lego
