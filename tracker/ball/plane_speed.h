#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "tracker/core/camera.h"

namespace lego {

// One 2D ball observation: the scene time it was seen at (include the rolling
// shutter row delay if the camera has one) and its pixel.
struct TimedPixel {
  double time_s = 0;
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();
};

// The paper's single-camera speed estimate (Sec. "Ball speed"): every pixel ray
// is intersected with a vertical plane from the plate toward the mound.
struct PlaneSpeedOptions {
  // Per-frame speeds outside [min, max] are dropped (the paper: 60-105 mph).
  double min_speed_mph = 60;
  double max_speed_mph = 105;
  // Rotation of the plane about the vertical axis through the plate tip (the
  // world origin), per batter side. 0: the plane x = 0 through the mound
  // (0, 18.44, 0). Positive turns the plane's direction toward the mound
  // counterclockwise seen from above (its far end toward -x, third base).
  double plane_rotation_deg = 0;
  // Shift of the rotated plane along its horizontal normal (cos r, sin r, 0),
  // metres; the paper suggests the plane be moved toward one camera. 0 = paper.
  double plane_offset_m = 0;
  // Time assigned to the speed between observations i and i+1: false = t_i
  // (the paper's speed "of frame i", so the fit evaluated at the first
  // observation's time is the paper's intercept); true = (t_i + t_{i+1}) / 2,
  // at which a difference quotient is exact for constant acceleration along
  // a line.
  bool time_speeds_at_midpoint = false;

  // Throws InputError naming the field: 0 < min_speed_mph < max_speed_mph,
  // |plane_rotation_deg| < 90, all finite.
  void Check() const;
};

struct PlaneSpeedResult {
  // Plane intersections of the observations whose ray meets the plane in
  // front of the camera, in time order, with their times.
  std::vector<Eigen::Vector3d> points_m;
  std::vector<double> times_s;
  // Speeds |p_{i+1} - p_i| / (t_{i+1} - t_i) of consecutive points that lie in
  // [min_speed_mph, max_speed_mph], and the time assigned to each.
  std::vector<double> speeds_mps;
  std::vector<double> speed_times_s;
  // Least-squares line speed(t) = release_speed_mps + slope_mps2 (t - t_release),
  // evaluated at the release time (NaN unless ok).
  double release_speed_mps = 0;
  double slope_mps2 = 0;
  double release_time_s = 0;
  // True when at least two speeds were kept and the line's speed at the
  // release time lies in [min_speed_mph, max_speed_mph] too; otherwise
  // `reason` says why not.
  bool ok = false;
  std::string reason;
};

// Unit horizontal normal n = (cos r, sin r, 0), r = plane_rotation_deg, of the
// speed plane {p : n . p = plane_offset_m}.
Eigen::Vector3d PlaneSpeedNormal(const PlaneSpeedOptions& options);

// Single-camera release speed by the vertical-plane approximation. Observations
// may come in any order (they are sorted by time); pairs with equal times are
// skipped. `release_time_s` is where the speed line is evaluated; nullopt means
// the first observation's time (with the default options: the paper's
// intercept). Throws InputError when options are invalid or an input is not
// finite.
PlaneSpeedResult EstimatePlaneSpeed(const std::vector<TimedPixel>& track, const Camera& camera,
                                    std::optional<double> release_time_s = std::nullopt,
                                    const PlaneSpeedOptions& options = {});

}  // namespace lego
