#pragma once

#include <Eigen/Core>
#include <vector>

#include "tracker/core/camera.h"

namespace lego {

// How TriangulatePixels combines the views.
enum class TriangulationMethod {
  kMidpoint,  // least squares of perpendicular distances to the pixel rays (closed form)
  kDlt,       // linear DLT on undistorted normalized coordinates (SVD), cheirality ignored
};

struct TriangulationOptions {
  // Rays whose largest pairwise angle is below this are flagged near-parallel
  // (COLMAP's default minimum triangulation angle).
  double min_angle_deg = 1.5;
  TriangulationMethod method = TriangulationMethod::kMidpoint;

  // Throws InputError naming the field: min_angle_deg must lie in [0, 90).
  void Check() const;
};

struct TriangulatedPoint {
  // The estimate; meaningful only when ok.
  Eigen::Vector3d point_m = Eigen::Vector3d::Zero();
  // Largest angle between any two of the rays, as lines (0..90 deg).
  double angle_deg = 0;
  // angle_deg < min_angle_deg: the depth along the rays is poorly determined.
  bool near_parallel = true;
  // The point lies in front of every ray origin (positive distance along each).
  bool in_front = false;
  // RMS perpendicular distance from point_m to the rays, metres.
  double rms_ray_distance_m = 0;
  // RMS pixel distance between the reprojected point and the input pixels;
  // only set by TriangulatePixels (NaN otherwise, or when a view sees it behind).
  double rms_reprojection_px = 0;
  // False when the system is singular (fewer than 2 rays or all rays parallel).
  bool ok = false;
};

// Point minimizing the sum of squared perpendicular distances to N >= 2 rays,
// closed form: (sum (I - d d^T)) p = sum (I - d d^T) o. Directions need not be
// unit length (they are normalized). Exact for rays through a common point.
// Throws InputError when options are invalid or a ray is not finite or has
// zero direction.
TriangulatedPoint TriangulateRays(const std::vector<Ray3d>& rays,
                                  const TriangulationOptions& options = {});

// Triangulates one point seen at `pixels[i]` by `cameras[i]` (lens distortion
// handled by the camera model), by options.method. Exact (to rounding) for
// exact projections of a point. Throws InputError when sizes differ or options
// are invalid.
TriangulatedPoint TriangulatePixels(const std::vector<Camera>& cameras,
                                    const std::vector<Eigen::Vector2d>& pixels,
                                    const TriangulationOptions& options = {});

// Angle in degrees between two lines with directions a and b, in [0, 90]
// (COLMAP's min(angle, 180 - angle)); 0 when either direction is zero.
double LineAngleDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b);

}  // namespace lego
