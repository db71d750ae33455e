#include "tracker/ball/plane_speed.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "tracker/core/input_error.h"
#include "tracker/core/units.h"

namespace lego {

void PlaneSpeedOptions::Check() const {
  if (!(std::isfinite(min_speed_mph) && min_speed_mph > 0)) {
    throw InputError("PlaneSpeedOptions.min_speed_mph", "must be finite and > 0");
  }
  if (!(std::isfinite(max_speed_mph) && max_speed_mph > min_speed_mph)) {
    throw InputError("PlaneSpeedOptions.max_speed_mph", "must be finite and > min_speed_mph");
  }
  if (!(std::abs(plane_rotation_deg) < 90)) {
    throw InputError("PlaneSpeedOptions.plane_rotation_deg", "must lie in (-90, 90)");
  }
  if (!std::isfinite(plane_offset_m)) {
    throw InputError("PlaneSpeedOptions.plane_offset_m", "must be finite");
  }
}

Eigen::Vector3d PlaneSpeedNormal(const PlaneSpeedOptions& options) {
  const double r = options.plane_rotation_deg * kPi / 180.0;
  return {std::cos(r), std::sin(r), 0.0};
}

namespace {

// Where the rays through the observed pixels meet the speed plane (rays
// parallel to it or meeting it behind the camera are dropped).
void IntersectPlane(const std::vector<TimedPixel>& sorted, const Camera& camera,
                    const Eigen::Vector3d& normal, const PlaneSpeedOptions& options,
                    PlaneSpeedResult* result) {
  for (const TimedPixel& obs : sorted) {
    const Ray3d ray = camera.RayThroughPixel(obs.pixel);
    const double denom = normal.dot(ray.direction);
    if (std::abs(denom) < 1e-12) continue;  // ray parallel to the plane
    const double s = (options.plane_offset_m - normal.dot(ray.origin)) / denom;
    if (!(s > 0)) continue;  // plane behind the camera along this ray
    result->points_m.push_back(ray.origin + s * ray.direction);
    result->times_s.push_back(obs.time_s);
  }
}

// The speeds between consecutive plane points within the speed range;
// returns how many were out of it.
int FrameSpeeds(const PlaneSpeedOptions& options, PlaneSpeedResult* result) {
  const double min_mps = MphToMps(options.min_speed_mph);
  const double max_mps = MphToMps(options.max_speed_mph);
  int out_of_range = 0;
  for (size_t i = 0; i + 1 < result->points_m.size(); ++i) {
    const double dt = result->times_s[i + 1] - result->times_s[i];
    if (!(dt > 0)) continue;
    const double speed = (result->points_m[i + 1] - result->points_m[i]).norm() / dt;
    if (speed < min_mps || speed > max_mps) {
      ++out_of_range;
      continue;
    }
    result->speeds_mps.push_back(speed);
    result->speed_times_s.push_back(options.time_speeds_at_midpoint
                                        ? 0.5 * (result->times_s[i] + result->times_s[i + 1])
                                        : result->times_s[i]);
  }

  return out_of_range;
}

// A line through the kept speeds in time, extrapolated to the release time.
void FitReleaseSpeed(int out_of_range, const PlaneSpeedOptions& options, PlaneSpeedResult* result) {
  const size_t n = result->speeds_mps.size();
  if (n < 2) {
    result->reason = fmt::format(
        "need at least 2 per-frame speeds in [{:f}, {:f}] mph, got {} ({} plane points, {} "
        "speeds out of range)",
        options.min_speed_mph, options.max_speed_mph, n, result->points_m.size(), out_of_range);
    return;
  }
  // Line fit in time centred on the release time: speed = b0 + b1 (t - t_release).
  double mean_t = 0, mean_v = 0;
  for (size_t i = 0; i < n; ++i) {
    mean_t += result->speed_times_s[i] - result->release_time_s;
    mean_v += result->speeds_mps[i];
  }
  mean_t /= n;
  mean_v /= n;
  double stt = 0, stv = 0;
  for (size_t i = 0; i < n; ++i) {
    const double dt = result->speed_times_s[i] - result->release_time_s - mean_t;
    stt += dt * dt;
    stv += dt * (result->speeds_mps[i] - mean_v);
  }
  if (!(stt > 0)) {
    result->reason = "all kept speeds have the same time";
    return;
  }
  result->slope_mps2 = stv / stt;
  const double at_release = mean_v - result->slope_mps2 * mean_t;
  // The line is extrapolated to the release time; far from the kept speeds
  // (a short track long after the release) it can leave the physical range.
  const double at_release_mph = MpsToMph(at_release);
  if (!(at_release_mph >= options.min_speed_mph && at_release_mph <= options.max_speed_mph)) {
    result->reason = fmt::format(
        "the line through the {} kept speeds gives {:f} mph at the release time, outside [{:f}, "
        "{:f}] mph",
        n, at_release_mph, options.min_speed_mph, options.max_speed_mph);
    return;
  }
  result->release_speed_mps = at_release;
  result->ok = true;
}

}  // namespace

PlaneSpeedResult EstimatePlaneSpeed(const std::vector<TimedPixel>& track, const Camera& camera,
                                    std::optional<double> release_time_s,
                                    const PlaneSpeedOptions& options) {
  options.Check();
  for (size_t i = 0; i < track.size(); ++i) {
    if (!std::isfinite(track[i].time_s) || !track[i].pixel.allFinite()) {
      throw InputError(fmt::format("EstimatePlaneSpeed: track[{}]", i),
                       "time_s and pixel must be finite");
    }
  }
  if (release_time_s && !std::isfinite(*release_time_s)) {
    throw InputError("EstimatePlaneSpeed: release_time_s", "must be finite");
  }
  PlaneSpeedResult result;
  result.release_speed_mps = std::numeric_limits<double>::quiet_NaN();
  result.slope_mps2 = std::numeric_limits<double>::quiet_NaN();
  std::vector<TimedPixel> sorted = track;
  std::stable_sort(sorted.begin(), sorted.end(),
                   [](const TimedPixel& a, const TimedPixel& b) { return a.time_s < b.time_s; });
  result.release_time_s = release_time_s   ? *release_time_s
                          : sorted.empty() ? std::numeric_limits<double>::quiet_NaN()
                                           : sorted.front().time_s;

  IntersectPlane(sorted, camera, PlaneSpeedNormal(options), options, &result);
  const int out_of_range = FrameSpeeds(options, &result);
  FitReleaseSpeed(out_of_range, options, &result);
  return result;
}

}  // namespace lego
