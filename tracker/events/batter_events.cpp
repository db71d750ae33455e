#include "tracker/events/batter_events.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "tracker/core/input_error.h"
#include "tracker/core/median.h"
#include "tracker/core/option_check.h"

namespace lego {

namespace {

// The median over `joints` of the x-gradient at each series index; nullopt
// where fewer than half of them have a gradient.
std::vector<std::optional<double>> MedianXGradient(const BodyJointSeries& s,
                                                   const std::vector<int>& joints) {
  const int n = static_cast<int>(s.px.size());
  const size_t needed = (joints.size() + 1) / 2;
  std::vector<std::optional<double>> out(n);
  std::vector<double> g;
  for (int i = 0; i < n; ++i) {
    g.clear();
    for (int j : joints) {
      const bool prev = i > 0 && s.valid[i - 1][j];
      const bool next = i + 1 < n && s.valid[i + 1][j];
      const bool here = s.valid[i][j];
      if (prev && next) {
        g.push_back(0.5 * (s.px[i + 1][j].x() - s.px[i - 1][j].x()));
      } else if (here && next) {
        g.push_back(s.px[i + 1][j].x() - s.px[i][j].x());
      } else if (here && prev) {
        g.push_back(s.px[i][j].x() - s.px[i - 1][j].x());
      }
    }
    if (!g.empty() && g.size() >= needed) out[i] = MedianInPlace(g);
  }
  return out;
}

// Sign of the median joint's x displacement from its first found sample at or
// after index `from` to its last found sample; 0 when unmeasurable or zero.
int InferDirection(const BodyJointSeries& s, int from, const std::vector<int>& joints) {
  const int n = static_cast<int>(s.px.size());
  std::vector<double> d;
  for (int j : joints) {
    int a = std::max(0, from), b = n - 1;
    while (a < n && !s.valid[a][j]) ++a;
    while (b >= 0 && !s.valid[b][j]) --b;
    if (a < b) d.push_back(s.px[b][j].x() - s.px[a][j].x());
  }
  if (d.empty()) return 0;
  const double m = MedianInPlace(d);
  return m > 0 ? 1 : (m < 0 ? -1 : 0);
}

// The batter's motion summed frame by frame: 0 at the first index from
// `from` where at least half of `joints` are found, then at each later such
// index the previous value plus the median, over the joints found there and
// at the previous such index, of the joint's motion between them projected
// on `axis` and times `scale`; invalid elsewhere (fewer than half the joints,
// or fewer than half found at both ends of the step).
// Why not each joint's displacement from a reference position: the median of
// displacements shifts with every joint's reference sample, and one noisy
// reference offsets that joint for the whole series. The per-step median
// needs no reference, and a glitch of one joint enters only the steps where it
// outvotes the others.
void MedianCumulativeMotion(const BodyJointSeries& s, const std::vector<int>& joints, int from,
                            const Eigen::Vector2d& axis, double scale, std::vector<double>* x,
                            std::vector<bool>* valid) {
  const int n = static_cast<int>(s.px.size());
  x->assign(n, 0.0);
  valid->assign(n, false);
  const size_t needed = (joints.size() + 1) / 2;
  auto found = [&](int i) {
    size_t count = 0;
    for (int j : joints) count += s.valid[i][j] ? 1 : 0;
    return count >= needed;
  };
  int prev = -1;
  std::vector<double> step;
  for (int i = std::max(0, from); i < n; ++i) {
    if (!found(i)) continue;
    if (prev < 0) {
      (*valid)[i] = true;
      prev = i;
      continue;
    }
    step.clear();
    for (int j : joints) {
      if (s.valid[i][j] && s.valid[prev][j]) {
        step.push_back(scale * axis.dot(s.px[i][j] - s.px[prev][j]));
      }
    }
    if (step.size() < needed) continue;
    (*x)[i] = (*x)[prev] + MedianInPlace(step);
    (*valid)[i] = true;
    prev = i;
  }
}

}  // namespace

double BatterBodyHeightPx(const BodyJointSeries& batter) {
  std::vector<double> heights;
  for (size_t i = 0; i < batter.px.size(); ++i) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    int found = 0;
    for (int j = 0; j < 12; ++j) {
      if (!batter.valid[i][j]) continue;
      lo = std::min(lo, batter.px[i][j].y());
      hi = std::max(hi, batter.px[i][j].y());
      ++found;
    }
    if (found >= 6) heights.push_back(hi - lo);
  }
  return heights.empty() ? 0.0 : MedianInPlace(heights);
}

std::optional<int> FitRestThenAccelerationOnset(const std::vector<double>& x,
                                                const std::vector<bool>& valid, int first_frame,
                                                int direction, int t0_min, int t0_max) {
  int count = 0;
  for (size_t i = 0; i < x.size() && i < valid.size(); ++i) count += valid[i];
  if (count < 3 || direction == 0) return std::nullopt;
  std::optional<int> best;
  double best_sse = std::numeric_limits<double>::infinity();
  for (int t0 = t0_min; t0 <= t0_max; ++t0) {
    // Linear least squares of y = c + a u with u = max(0, t - t0)^2.
    double n = 0, su = 0, sy = 0, suu = 0, suy = 0, syy = 0;
    for (size_t i = 0; i < x.size() && i < valid.size(); ++i) {
      if (!valid[i]) continue;
      const double dt = std::max(0.0, static_cast<double>(first_frame + static_cast<int>(i) - t0));
      const double u = dt * dt, y = x[i];
      n += 1;
      su += u;
      sy += y;
      suu += u * u;
      suy += u * y;
      syy += y * y;
    }
    const double det = n * suu - su * su;
    if (!(det > 0)) continue;
    const double a = (n * suy - su * sy) / det;
    if (!(a * direction > 0)) continue;
    const double c = (sy - a * su) / n;
    // Residual sum of squares, expanded.
    const double sse = syy - 2 * c * sy - 2 * a * suy + n * c * c + 2 * a * c * su + a * a * suu;
    if (!best || sse < best_sse - 1e-12 * std::max(1.0, std::abs(best_sse))) {
      best_sse = sse;
      best = t0;
    }
  }
  return best;
}

void BatterEventsOptions::Check() const {
  const OptionCheck require("BatterEventsOptions");
  require(std::isfinite(gradient_threshold_px) && gradient_threshold_px > 0,
          "gradient_threshold_px", fmt::format("finite and > 0, got {:f}", gradient_threshold_px));
  require(std::isfinite(threshold_step_px) && threshold_step_px > 0, "threshold_step_px",
          fmt::format("finite and > 0, got {:f}", threshold_step_px));
  require(
      std::isfinite(min_gradient_threshold_px) && min_gradient_threshold_px > 0 &&
          min_gradient_threshold_px <= gradient_threshold_px,
      "min_gradient_threshold_px",
      fmt::format("finite, > 0 and <= gradient_threshold_px, got {:f}", min_gradient_threshold_px));
  require(first_step_method == FirstStepMethod::kGradientThreshold ||
              first_step_method == FirstStepMethod::kDisplacementOnset,
          "first_step_method", "one of kGradientThreshold, kDisplacementOnset");
  require(std::isfinite(leave_body_heights) && leave_body_heights > 0, "leave_body_heights",
          fmt::format("finite and > 0, got {:f}", leave_body_heights));
  require(onset_window >= 2, "onset_window", fmt::format(">= 2, got {}", onset_window));
  require(min_run_frames >= 1, "min_run_frames", fmt::format(">= 1, got {}", min_run_frames));
  require(!gradient_joints.empty(), "gradient_joints", "non-empty");
  for (int j : gradient_joints) {
    require(j >= 0 && j < 12, "gradient_joints", fmt::format("slots in [0, 12), got {}", j));
  }
  require(!displacement_joints.empty(), "displacement_joints", "non-empty");
  for (int j : displacement_joints) {
    require(j >= 0 && j < 12, "displacement_joints", fmt::format("slots in [0, 12), got {}", j));
  }
  require(run_direction == RunDirection::kEither || run_direction == RunDirection::kPositiveX ||
              run_direction == RunDirection::kNegativeX || run_direction == RunDirection::kInfer,
          "run_direction", "one of kEither, kPositiveX, kNegativeX, kInfer");
  require(first_step_after_release_min >= 0, "first_step_after_release_min",
          fmt::format(">= 0, got {}", first_step_after_release_min));
  require(first_step_after_release_max >= first_step_after_release_min,
          "first_step_after_release_max",
          fmt::format(">= first_step_after_release_min, got {}", first_step_after_release_max));
  require(leg_lift_before_release >= 0, "leg_lift_before_release",
          fmt::format(">= 0, got {}", leg_lift_before_release));
  require(leg_lift_before_first_step >= 0, "leg_lift_before_first_step",
          fmt::format(">= 0, got {}", leg_lift_before_first_step));
  require(first_step_default_after_release >= 0, "first_step_default_after_release",
          fmt::format(">= 0, got {}", first_step_default_after_release));
  require(leg_lift_after_release_max >= -1, "leg_lift_after_release_max",
          fmt::format(">= 0, or -1 for no cap, got {}", leg_lift_after_release_max));
  require(rest_before_lift >= 0, "rest_before_lift", fmt::format(">= 0, got {}", rest_before_lift));
  require(foot_down_range >= 1, "foot_down_range", fmt::format(">= 1, got {}", foot_down_range));
  require(leg_height == LegHeight::kMeanOfBothLegs || leg_height == LegHeight::kHigherLeg,
          "leg_height", "one of kMeanOfBothLegs, kHigherLeg");
  require(std::isfinite(reference_fps) && reference_fps > 0, "reference_fps",
          fmt::format("finite and > 0, got {:f}", reference_fps));
}

namespace {

// The first step by displacement onset: the first frame of [lo, hi] where the
// median cumulative motion has left its extreme by leave_body_heights, timed
// back to the onset of the acceleration that took it there.
std::optional<BatterFirstStep> FirstStepByDisplacementOnset(const BodyJointSeries& batter, int lo,
                                                            int hi, int direction,
                                                            const BatterEventsOptions& options,
                                                            const BatterRunView* run_view) {
  const double fps = batter.fps, ref = options.reference_fps;
  const double leave = options.leave_body_heights * BatterBodyHeightPx(batter);
  if (!(leave > 0)) return std::nullopt;
  const int back = ScaleFrameCount(options.onset_window, fps, ref, 2);
  Eigen::Vector2d axis = Eigen::Vector2d::UnitX();
  double scale = 1;
  if (run_view && options.use_run_view) {
    axis = run_view->direction;
    scale = run_view->px_per_m_upright / run_view->px_per_m_along_run;
    direction = 1;
  }
  std::vector<double> x;
  std::vector<bool> valid;
  MedianCumulativeMotion(batter, options.displacement_joints, lo - back, axis, scale, &x, &valid);
  double lowest = std::numeric_limits<double>::infinity(), highest = -lowest;
  for (int e = lo; e <= hi; ++e) {
    if (!valid[e]) continue;
    lowest = std::min(lowest, x[e]);
    highest = std::max(highest, x[e]);
    int sign = 0;
    if (direction >= 0 && x[e] - lowest >= leave) sign = 1;
    if (sign == 0 && direction <= 0 && highest - x[e] >= leave) sign = -1;
    if (sign == 0) continue;
    const int from = std::max(0, e - back);
    const std::vector<double> xs(x.begin() + from, x.begin() + e + 1);
    const std::vector<bool> vs(valid.begin() + from, valid.begin() + e + 1);
    const int f0 = batter.first_frame + from, fe = batter.first_frame + e;
    const std::optional<int> t0 = FitRestThenAccelerationOnset(xs, vs, f0, sign, f0, fe - 1);
    BatterFirstStep out;
    out.frame = t0 ? *t0 : fe;
    out.direction = sign;
    return out;
  }
  return std::nullopt;
}

// The first step by gradient: the first run of min_run_frames frames of
// [lo, hi] whose median x gradient exceeds a threshold, lowered step by step
// from gradient_threshold_px to min_gradient_threshold_px.
std::optional<BatterFirstStep> FirstStepByGradient(const BodyJointSeries& batter, int lo, int hi,
                                                   int direction,
                                                   const BatterEventsOptions& options) {
  const double fps = batter.fps, ref = options.reference_fps;
  const std::vector<std::optional<double>> grad = MedianXGradient(batter, options.gradient_joints);
  const int run = ScaleFrameCount(options.min_run_frames, fps, ref, 1);
  // Pixels per frame at `ref` become ref / fps times as many per frame at fps.
  const double to_fps = ref / fps;
  const double start = options.gradient_threshold_px * to_fps;
  const double step = options.threshold_step_px * to_fps;
  const double floor = options.min_gradient_threshold_px * to_fps;
  for (int k = 0;; ++k) {
    const double level = start - k * step;
    // A small tolerance so that e.g. 4 - 12 * 0.3 counts as 0.4.
    if (level < floor * (1 - 1e-9)) return std::nullopt;
    int count = 0;
    for (int i = lo; i <= hi; ++i) {
      const bool over =
          grad[i] && (direction == 0 ? std::abs(*grad[i]) > level : direction * *grad[i] > level);
      count = over ? count + 1 : 0;
      if (count == run) {
        const int first = i - run + 1;
        BatterFirstStep out;
        out.frame = batter.first_frame + first;
        out.threshold_px_per_frame = level;
        out.direction = direction != 0 ? direction : (*grad[first] > 0 ? 1 : -1);
        return out;
      }
    }
  }
}

}  // namespace

std::optional<BatterFirstStep> DetectBatterFirstStep(const BodyJointSeries& batter,
                                                     std::optional<int> release_frame,
                                                     const BatterEventsOptions& options,
                                                     const BatterRunView* run_view) {
  options.Check();
  CheckBodyJointSeries(batter, "DetectBatterFirstStep(batter)");
  const int n = static_cast<int>(batter.px.size());
  if (n == 0) return std::nullopt;
  const double fps = batter.fps, ref = options.reference_fps;

  // Search window as series indices [lo, hi].
  int lo = 0, hi = n - 1;
  if (release_frame) {
    const long a = static_cast<long>(*release_frame) +
                   ScaleFrameCount(options.first_step_after_release_min, fps, ref, 0);
    const long b = static_cast<long>(*release_frame) +
                   ScaleFrameCount(options.first_step_after_release_max, fps, ref, 0);
    lo = static_cast<int>(std::max<long>(0, a - batter.first_frame));
    hi = static_cast<int>(std::min<long>(n - 1, b - batter.first_frame));
  }
  if (lo > hi) return std::nullopt;

  int direction = 0;  // 0: either
  switch (options.run_direction) {
    case RunDirection::kPositiveX:
      direction = 1;
      break;
    case RunDirection::kNegativeX:
      direction = -1;
      break;
    case RunDirection::kInfer:
      direction = InferDirection(batter, lo, options.gradient_joints);
      break;
    case RunDirection::kEither:
      break;
  }

  if (options.first_step_method == FirstStepMethod::kDisplacementOnset) {
    return FirstStepByDisplacementOnset(batter, lo, hi, direction, options, run_view);
  }
  return FirstStepByGradient(batter, lo, hi, direction, options);
}

std::optional<BatterLegLift> DetectBatterLegLift(const BodyJointSeries& batter, int release_frame,
                                                 std::optional<int> first_step_frame,
                                                 const BatterEventsOptions& options) {
  options.Check();
  CheckBodyJointSeries(batter, "DetectBatterLegLift(batter)");
  const double fps = batter.fps, ref = options.reference_fps;
  const int s =
      first_step_frame
          ? *first_step_frame
          : release_frame + ScaleFrameCount(options.first_step_default_after_release, fps, ref, 0);
  BatterLegLift out;
  out.window_first_frame =
      release_frame - ScaleFrameCount(options.leg_lift_before_release, fps, ref, 0);
  out.window_last_frame = s - ScaleFrameCount(options.leg_lift_before_first_step, fps, ref, 0);
  if (options.leg_lift_after_release_max >= 0) {
    out.window_last_frame =
        std::min(out.window_last_frame,
                 release_frame + ScaleFrameCount(options.leg_lift_after_release_max, fps, ref, 0));
  }

  auto y_at = [&](int frame) -> std::optional<double> {
    const int i = SeriesIndex(batter, frame);
    if (i < 0) return std::nullopt;
    return LegHeightY(batter, i, options.leg_height);
  };

  std::optional<int> lift;
  double best = std::numeric_limits<double>::infinity();
  for (int f = out.window_first_frame; f <= out.window_last_frame; ++f) {
    const std::optional<double> y = y_at(f);
    if (y && *y < best) {
      best = *y;
      lift = f;
    }
  }
  if (!lift) return std::nullopt;
  out.leg_lift_frame = *lift;

  double sum = 0;
  int count = 0;
  const int rest_end = *lift - ScaleFrameCount(options.rest_before_lift, fps, ref, 0);
  for (int f = batter.first_frame; f <= rest_end; ++f) {
    if (const std::optional<double> y = y_at(f)) {
      sum += *y;
      ++count;
    }
  }
  if (count == 0) return out;
  const double m = sum / count;
  out.rest_leg_y_px = m;

  const int range = ScaleFrameCount(options.foot_down_range, fps, ref, 1);
  double closest = std::numeric_limits<double>::infinity();
  for (int f = *lift; f <= *lift + range; ++f) {
    const std::optional<double> y = y_at(f);
    if (y && std::abs(*y - m) < closest) {
      closest = std::abs(*y - m);
      out.foot_down_frame = f;
    }
  }
  return out;
}

BatterEvents DetectBatterEvents(const BodyJointSeries& batter, std::optional<int> release_frame,
                                const BatterEventsOptions& options, const BatterRunView* run_view) {
  BatterEvents out;
  out.first_step = DetectBatterFirstStep(batter, release_frame, options, run_view);
  if (release_frame) {
    out.leg_lift = DetectBatterLegLift(
        batter, *release_frame,
        out.first_step ? std::optional<int>(out.first_step->frame) : std::nullopt, options);
  }
  return out;
}

}  // namespace lego
