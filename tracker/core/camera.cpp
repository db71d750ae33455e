#include "tracker/core/camera.h"

#include <algorithm>
#include <cmath>

#include "tracker/core/units.h"

namespace lego {

Eigen::Vector3d Camera::CenterInWorld() const { return cam_from_world.Inverse().translation; }

Eigen::Vector2d Camera::Distort(const Eigen::Vector2d& u) const {
  const double k1 = distortion[0], k2 = distortion[1], p1 = distortion[2], p2 = distortion[3],
               k3 = distortion[4];
  const double x = u.x(), y = u.y();
  const double r2 = x * x + y * y;
  const double radial = 1 + r2 * (k1 + r2 * (k2 + r2 * k3));
  return {x * radial + 2 * p1 * x * y + p2 * (r2 + 2 * x * x),
          y * radial + p1 * (r2 + 2 * y * y) + 2 * p2 * x * y};
}

Eigen::Vector2d Camera::Undistort(const Eigen::Vector2d& d) const {
  Eigen::Vector2d u = d;
  for (int iter = 0; iter < 100; ++iter) {
    const Eigen::Vector2d err = Distort(u) - d;
    if (err.squaredNorm() < 1e-26) break;
    // Newton step with a numeric Jacobian: converges where fixed point stalls.
    const double h = 1e-7;
    Eigen::Matrix2d jac;
    jac.col(0) =
        (Distort(u + Eigen::Vector2d(h, 0)) - Distort(u - Eigen::Vector2d(h, 0))) / (2 * h);
    jac.col(1) =
        (Distort(u + Eigen::Vector2d(0, h)) - Distort(u - Eigen::Vector2d(0, h))) / (2 * h);
    u -= jac.inverse() * err;
  }
  return u;
}

std::optional<Eigen::Vector2d> Camera::ProjectToPixel(const Eigen::Vector3d& p_in_world) const {
  const Eigen::Vector3d p_in_cam = cam_from_world * p_in_world;
  if (p_in_cam.z() <= 1e-9) return std::nullopt;
  const Eigen::Vector2d d = Distort(p_in_cam.head<2>() / p_in_cam.z());
  return Eigen::Vector2d(fx * d.x() + cx, fy * d.y() + cy);
}

Ray3d Camera::RayThroughPixel(const Eigen::Vector2d& pixel) const {
  const Eigen::Vector2d d((pixel.x() - cx) / fx, (pixel.y() - cy) / fy);
  const Eigen::Vector2d u = Undistort(d);
  const Rigid3d world_from_cam = cam_from_world.Inverse();
  Ray3d ray;
  ray.origin = world_from_cam.translation;
  ray.direction = (world_from_cam.rotation * Eigen::Vector3d(u.x(), u.y(), 1.0)).normalized();
  return ray;
}

bool Camera::InImage(const Eigen::Vector2d& pixel) const {
  return pixel.x() >= -0.5 && pixel.y() >= -0.5 && pixel.x() < width - 0.5 &&
         pixel.y() < height - 0.5;
}

double Camera::PixelMidTime(int frame, const Eigen::Vector2d& pixel) const {
  const double row = std::clamp(pixel.y(), 0.0, double(height - 1));
  return FrameOpenTime(frame) + rolling_shutter_s * row / height + 0.5 * shutter_s;
}

int Camera::FrameAtTime(double t) const {
  return static_cast<int>(std::floor((t - clock_offset_s) * fps + 1e-9));
}

Camera Camera::LookAt(const std::string& name, const Eigen::Vector3d& position,
                      const Eigen::Vector3d& target, int width, int height, double hfov_deg) {
  Camera cam;
  cam.name = name;
  cam.width = width;
  cam.height = height;
  cam.fx = cam.fy = 0.5 * width / std::tan(0.5 * hfov_deg * kPi / 180.0);
  cam.cx = 0.5 * (width - 1);
  cam.cy = 0.5 * (height - 1);
  const Eigen::Vector3d forward = (target - position).normalized();
  Eigen::Vector3d right = forward.cross(Eigen::Vector3d::UnitZ());
  if (right.norm() < 1e-9) right = Eigen::Vector3d::UnitX();  // looking straight down/up
  right.normalize();
  const Eigen::Vector3d down = forward.cross(right);
  Eigen::Matrix3d world_from_cam_rot;
  world_from_cam_rot.col(0) = right;
  world_from_cam_rot.col(1) = down;
  world_from_cam_rot.col(2) = forward;
  Rigid3d world_from_cam;
  world_from_cam.rotation = Eigen::Quaterniond(world_from_cam_rot).normalized();
  world_from_cam.translation = position;
  cam.cam_from_world = world_from_cam.Inverse();
  return cam;
}

}  // namespace lego
