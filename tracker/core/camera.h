#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>

#include "tracker/core/rigid3.h"

namespace lego {

// A world-space ray: origin and unit direction.
struct Ray3d {
  Eigen::Vector3d origin;
  Eigen::Vector3d direction;
};

// One calibrated camera block: OpenCV pinhole with plumb-bob distortion
// [k1, k2, p1, p2, k3], pixel origin at the centre of the top-left pixel, camera
// x right, y down, z forward; plus its time base.
struct Camera {
  std::string name;
  int width = 0;
  int height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;
  std::array<double, 5> distortion{0, 0, 0, 0, 0};
  Rigid3d cam_from_world;
  double fps = 0;
  double shutter_s = 0;
  double clock_offset_s = 0;
  // False when the block's clock is not synchronised with the others (real
  // rigs: separate recorders): clock_offset_s is then only a starting value,
  // and the multi-block fit estimates the offset against a reference block.
  bool clock_offset_known = true;
  double rolling_shutter_s = 0;

  // Camera centre in world coordinates.
  Eigen::Vector3d CenterInWorld() const;

  // Normalized image coordinates (x/z, y/z) through distortion and back.
  Eigen::Vector2d Distort(const Eigen::Vector2d& undistorted) const;
  // Inverts Distort by fixed-point iteration; accurate to < 1e-10 for the
  // moderate distortions of real lenses (|k1| < 0.5).
  Eigen::Vector2d Undistort(const Eigen::Vector2d& distorted) const;

  // Pixel of a world point, nullopt when it lies behind the camera (z <= 1e-9).
  // The pixel may lie outside the image.
  std::optional<Eigen::Vector2d> ProjectToPixel(const Eigen::Vector3d& p_in_world) const;
  // Unit ray in world coordinates through a pixel (inverse of ProjectToPixel).
  Ray3d RayThroughPixel(const Eigen::Vector2d& pixel) const;
  bool InImage(const Eigen::Vector2d& pixel) const;

  // Scene clock: exposure of frame i opens at clock_offset_s + i / fps (row 0).
  double FrameOpenTime(int frame) const { return clock_offset_s + frame / fps; }
  double FrameMidTime(int frame) const { return FrameOpenTime(frame) + 0.5 * shutter_s; }
  // Scene time at which `pixel` of frame `frame` was exposed: mid-exposure of
  // its row, which the rolling shutter delays by rolling_shutter_s * row /
  // height (the row clamped into the image).
  double PixelMidTime(int frame, const Eigen::Vector2d& pixel) const;
  // Frame whose exposure-open interval [open_i, open_{i+1}) contains time t.
  int FrameAtTime(double t) const;

  // Builds a camera at `position` looking at `target` with world +z up in the
  // image, horizontal field of view `hfov_deg`, principal point at the centre.
  static Camera LookAt(const std::string& name, const Eigen::Vector3d& position,
                       const Eigen::Vector3d& target, int width, int height, double hfov_deg);
};

}  // namespace lego
