#pragma once
// A camera's projection written once for Ceres' automatic derivatives: the
// cost functions of the trajectory fits project a templated world point with
// it (tracker/core/camera.h projects doubles).

#include <Eigen/Core>
#include <array>

#include "tracker/core/camera.h"

namespace lego {

// The pinhole and plumb-bob distortion of one Camera, held by value.
class CameraProjection {
 public:
  explicit CameraProjection(const Camera& camera)
      : rotation_(camera.cam_from_world.RotationMatrix()),
        translation_(camera.cam_from_world.translation),
        fx_(camera.fx),
        fy_(camera.fy),
        cx_(camera.cx),
        cy_(camera.cy),
        distortion_(camera.distortion) {}

  // Pixel of world point p (3 values); false when it is not in front of the
  // camera (z <= 1e-6 m). Equal to Camera::ProjectToPixel for doubles.
  template <typename T>
  bool operator()(const T* p, T* pixel) const {
    T pc[3];
    for (int r = 0; r < 3; ++r) {
      pc[r] = rotation_(r, 0) * p[0] + rotation_(r, 1) * p[1] + rotation_(r, 2) * p[2] +
              translation_(r);
    }
    if (!(pc[2] > T(1e-6))) return false;
    const T x = pc[0] / pc[2], y = pc[1] / pc[2];
    const double k1 = distortion_[0], k2 = distortion_[1], p1 = distortion_[2], p2 = distortion_[3],
                 k3 = distortion_[4];
    const T r2 = x * x + y * y;
    const T radial = 1.0 + r2 * (k1 + r2 * (k2 + r2 * k3));
    const T xd = x * radial + 2.0 * p1 * x * y + p2 * (r2 + 2.0 * x * x);
    const T yd = y * radial + p1 * (r2 + 2.0 * y * y) + 2.0 * p2 * x * y;
    pixel[0] = fx_ * xd + cx_;
    pixel[1] = fy_ * yd + cy_;
    return true;
  }

 private:
  Eigen::Matrix3d rotation_;
  Eigen::Vector3d translation_;
  double fx_, fy_, cx_, cy_;
  std::array<double, 5> distortion_;
};

}  // namespace lego
