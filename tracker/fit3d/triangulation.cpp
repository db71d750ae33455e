#include "tracker/fit3d/triangulation.h"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "tracker/core/input_error.h"
#include "tracker/core/units.h"

namespace lego {
namespace {

constexpr double kRadToDeg = 180.0 / kPi;

// Fills the ray-derived diagnostics for `p` (angle, flags, distances).
void Diagnose(const std::vector<Ray3d>& unit_rays, const TriangulationOptions& options,
              TriangulatedPoint* out) {
  double max_angle = 0;
  for (size_t i = 0; i < unit_rays.size(); ++i) {
    for (size_t j = i + 1; j < unit_rays.size(); ++j) {
      max_angle = std::max(max_angle, LineAngleDeg(unit_rays[i].direction, unit_rays[j].direction));
    }
  }
  out->angle_deg = max_angle;
  out->near_parallel = max_angle < options.min_angle_deg;
  double sum_sq = 0;
  bool in_front = true;
  for (const Ray3d& ray : unit_rays) {
    const Eigen::Vector3d v = out->point_m - ray.origin;
    const double along = v.dot(ray.direction);
    if (!(along > 0)) in_front = false;
    sum_sq += (v - along * ray.direction).squaredNorm();
  }
  out->in_front = in_front;
  out->rms_ray_distance_m = std::sqrt(sum_sq / unit_rays.size());
}

std::vector<Ray3d> NormalizedRays(const std::vector<Ray3d>& rays) {
  std::vector<Ray3d> unit = rays;
  for (size_t i = 0; i < unit.size(); ++i) {
    const double norm = unit[i].direction.norm();
    if (!unit[i].origin.allFinite() || !unit[i].direction.allFinite() || !(norm > 0)) {
      throw InputError(fmt::format("TriangulateRays: rays[{}]", i),
                       "origin and direction must be finite and the direction non-zero");
    }
    unit[i].direction /= norm;
  }
  return unit;
}

}  // namespace

void TriangulationOptions::Check() const {
  if (!(min_angle_deg >= 0 && min_angle_deg < 90)) {
    throw InputError("TriangulationOptions.min_angle_deg",
                     fmt::format("must lie in [0, 90), got {:f}", min_angle_deg));
  }
}

double LineAngleDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const double cross = a.cross(b).norm();
  const double dot = std::abs(a.dot(b));
  if (cross == 0 && dot == 0) return 0;
  return std::atan2(cross, dot) * kRadToDeg;
}

TriangulatedPoint TriangulateRays(const std::vector<Ray3d>& rays,
                                  const TriangulationOptions& options) {
  options.Check();
  const std::vector<Ray3d> unit = NormalizedRays(rays);
  TriangulatedPoint out;
  out.rms_reprojection_px = std::numeric_limits<double>::quiet_NaN();
  if (unit.size() < 2) return out;
  Eigen::Matrix3d a = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  // Centre the origins so the solve does not lose digits to large coordinates.
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const Ray3d& ray : unit) centre += ray.origin;
  centre /= unit.size();
  for (const Ray3d& ray : unit) {
    const Eigen::Matrix3d proj =
        Eigen::Matrix3d::Identity() - ray.direction * ray.direction.transpose();
    a += proj;
    b += proj * (ray.origin - centre);
  }
  // A is symmetric PSD; its smallest eigenvalue is ~ sum sin^2 of the ray
  // angles and vanishes when all rays are parallel.
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(a);
  const double lambda_min = eig.eigenvalues()(0);
  if (!(lambda_min > 1e-14 * unit.size())) {
    Diagnose(unit, options, &out);
    return out;
  }
  const Eigen::Vector3d inv_lambda = eig.eigenvalues().cwiseInverse();
  out.point_m =
      centre + eig.eigenvectors() * inv_lambda.asDiagonal() * (eig.eigenvectors().transpose() * b);
  out.ok = true;
  Diagnose(unit, options, &out);
  return out;
}

TriangulatedPoint TriangulatePixels(const std::vector<Camera>& cameras,
                                    const std::vector<Eigen::Vector2d>& pixels,
                                    const TriangulationOptions& options) {
  options.Check();
  if (cameras.size() != pixels.size()) {
    throw InputError("TriangulatePixels", fmt::format("cameras ({}) and pixels ({}) differ in size",
                                                      cameras.size(), pixels.size()));
  }
  std::vector<Ray3d> rays;
  rays.reserve(cameras.size());
  for (size_t i = 0; i < cameras.size(); ++i) {
    if (!pixels[i].allFinite()) {
      throw InputError(fmt::format("TriangulatePixels: pixels[{}]", i), "must be finite");
    }
    rays.push_back(cameras[i].RayThroughPixel(pixels[i]));
  }
  TriangulatedPoint out = TriangulateRays(rays, options);
  if (options.method == TriangulationMethod::kDlt && cameras.size() >= 2) {
    // Rows x (P3 . X) - (P1 . X) = 0, y (P3 . X) - (P2 . X) = 0 with P = [R | t]
    // and (x, y) undistorted normalized coordinates; the null vector of A.
    Eigen::MatrixXd a(2 * cameras.size(), 4);
    for (size_t i = 0; i < cameras.size(); ++i) {
      const Camera& cam = cameras[i];
      const Eigen::Vector2d n =
          cam.Undistort({(pixels[i].x() - cam.cx) / cam.fx, (pixels[i].y() - cam.cy) / cam.fy});
      Eigen::Matrix<double, 3, 4> p;
      p.leftCols<3>() = cam.cam_from_world.RotationMatrix();
      p.col(3) = cam.cam_from_world.translation;
      a.row(2 * i) = n.x() * p.row(2) - p.row(0);
      a.row(2 * i + 1) = n.y() * p.row(2) - p.row(1);
    }
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(a, Eigen::ComputeFullV);
    const Eigen::Vector4d x = svd.matrixV().col(3);
    if (std::abs(x(3)) > 1e-14 * x.head<3>().norm() && out.ok) {
      out.point_m = x.head<3>() / x(3);
      std::vector<Ray3d> unit = rays;  // RayThroughPixel returns unit directions
      Diagnose(unit, options, &out);
    } else {
      out.ok = false;
    }
  }
  if (out.ok) {
    double sum_sq = 0;
    bool all_visible = true;
    for (size_t i = 0; i < cameras.size(); ++i) {
      const std::optional<Eigen::Vector2d> px = cameras[i].ProjectToPixel(out.point_m);
      if (!px) {
        all_visible = false;
        break;
      }
      sum_sq += (*px - pixels[i]).squaredNorm();
    }
    out.rms_reprojection_px =
        all_visible ? std::sqrt(sum_sq / cameras.size()) : std::numeric_limits<double>::quiet_NaN();
  }
  return out;
}

}  // namespace lego
