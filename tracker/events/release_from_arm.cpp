#include "tracker/events/release_from_arm.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "tracker/core/input_error.h"
#include "tracker/core/option_check.h"

namespace lego {

namespace {

// Median elbow-wrist distance over the frames with both found; 0 if none.
double MedianForearm(const BodyJointSeries& s, int elbow, int wrist) {
  std::vector<double> d;
  for (size_t i = 0; i < s.px.size(); ++i) {
    if (s.valid[i][elbow] && s.valid[i][wrist])
      d.push_back((s.px[i][elbow] - s.px[i][wrist]).norm());
  }
  if (d.empty()) return 0;
  std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
  return d[d.size() / 2];
}

std::optional<WristSpeedPeak> FindPeak(const BodyJointSeries& s, int slot, int elbow, int lo,
                                       int hi, int half_window,
                                       const ReleaseFromArmOptions& options) {
  const int n = static_cast<int>(s.px.size());
  // speed[i] in px/frame where defined (both neighbours found), else -1.
  auto speed = [&](int i) -> double {
    if (i < 1 || i + 1 >= n || !s.valid[i - 1][slot] || !s.valid[i + 1][slot]) return -1;
    return 0.5 * (s.px[i + 1][slot] - s.px[i - 1][slot]).norm();
  };
  int best_i = -1;
  double best = -1;
  for (int i = lo; i <= hi; ++i) {
    const double v = speed(i);
    if (v > best) {
      best = v;
      best_i = i;
    }
  }
  if (best_i < 0) return std::nullopt;

  WristSpeedPeak peak;
  peak.frame = s.first_frame + best_i;
  peak.speed_px_per_s = best * s.fps;
  peak.refined_frame = peak.frame;
  const double a = speed(best_i - 1), c = speed(best_i + 1);
  if (a >= 0 && c >= 0) {
    const double denom = a - 2 * best + c;
    if (denom < 0) peak.refined_frame += std::clamp(0.5 * (a - c) / denom, -0.5, 0.5);
  }
  int found = 0;
  for (int i = best_i - half_window; i <= best_i + half_window; ++i) {
    if (i >= 0 && i < n && s.valid[i][slot]) ++found;
  }
  peak.found_fraction = static_cast<double>(found) / (2 * half_window + 1);
  // A maximum at the search range's edge with a faster frame just beyond it
  // is the speed still rising (or falling), not its peak.
  const bool local_max = a <= best && c <= best;
  peak.forearm_px = MedianForearm(s, elbow, slot);
  const double min_speed = options.min_peak_speed_forearms_per_s * peak.forearm_px;
  const bool fast = options.min_peak_speed_forearms_per_s == 0 ||
                    (peak.forearm_px > 0 && peak.speed_px_per_s >= min_speed);
  peak.reliable = peak.found_fraction >= options.min_found_fraction && local_max && fast;
  return peak;
}

}  // namespace

void ReleaseFromArmOptions::Check() const {
  const OptionCheck require("ReleaseFromArmOptions");
  require(reliability_half_window >= 1, "reliability_half_window",
          fmt::format(">= 1, got {}", reliability_half_window));
  require(std::isfinite(min_found_fraction) && min_found_fraction > 0 && min_found_fraction <= 1,
          "min_found_fraction", fmt::format("in (0, 1], got {:f}", min_found_fraction));
  require(std::isfinite(min_peak_speed_forearms_per_s) && min_peak_speed_forearms_per_s >= 0,
          "min_peak_speed_forearms_per_s",
          fmt::format("finite and >= 0, got {:f}", min_peak_speed_forearms_per_s));
  require(std::isfinite(reference_fps) && reference_fps > 0, "reference_fps",
          fmt::format("finite and > 0, got {:f}", reference_fps));
}

ReleaseFromArm EstimateReleaseFromArm(const BodyJointSeries& pitcher,
                                      const ReleaseFromArmOptions& options,
                                      std::optional<int> search_first,
                                      std::optional<int> search_last) {
  options.Check();
  CheckBodyJointSeries(pitcher, "EstimateReleaseFromArm(pitcher)");
  ReleaseFromArm out;
  const long n = static_cast<long>(pitcher.px.size());
  const long lo =
      search_first ? std::max<long>(0, static_cast<long>(*search_first) - pitcher.first_frame) : 0;
  const long hi = search_last
                      ? std::min<long>(n - 1, static_cast<long>(*search_last) - pitcher.first_frame)
                      : n - 1;
  if (n == 0 || lo > hi) return out;
  const int half =
      ScaleFrameCount(options.reliability_half_window, pitcher.fps, options.reference_fps, 1);
  const int wrists[2] = {BodyJointSlot(CocoJoint::kRightWrist),
                         BodyJointSlot(CocoJoint::kLeftWrist)};
  const int elbows[2] = {BodyJointSlot(CocoJoint::kRightElbow),
                         BodyJointSlot(CocoJoint::kLeftElbow)};
  for (int w = 0; w < 2; ++w) {
    out.wrists[w] = FindPeak(pitcher, wrists[w], elbows[w], static_cast<int>(lo),
                             static_cast<int>(hi), half, options);
  }
  int faster = -1;
  for (int w = 0; w < 2; ++w) {
    if (out.wrists[w] &&
        (faster < 0 || out.wrists[w]->speed_px_per_s > out.wrists[faster]->speed_px_per_s)) {
      faster = w;
    }
  }
  if (faster >= 0 && out.wrists[faster]->reliable) {
    out.throwing_arm = faster == 0 ? BodySide::kRight : BodySide::kLeft;
    out.release_frame = out.wrists[faster]->frame;
    out.release_frame_refined = out.wrists[faster]->refined_frame;
  }
  return out;
}

}  // namespace lego
