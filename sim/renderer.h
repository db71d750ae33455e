#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "sim/stadium_geometry.h"
#include "tracker/core/camera.h"

namespace lego {

// Sampling and parallelism of StadiumRenderer.
struct RenderOptions {
  // Stratified sub-pixel positions per pixel: the centres of an n × n grid.
  int spatial_samples_per_axis = 2;
  // Stratified ray times per spatial sample over the row's exposure; together
  // a pixel has spatial² × time_samples time strata, each jittered once.
  int time_samples = 8;
  // Worker threads; -1 = all cores. The image never depends on it.
  int num_threads = -1;

  // Throws lego::InputError naming the field: spatial_samples_per_axis in
  // [1, 8], time_samples in [1, 64], num_threads == -1 or >= 1.
  void Check() const;
};

// A sphere that moves during exposures (the ball). position_m(t) is sampled at
// the renderer's motion time steps inside each frame's exposure and linearly
// interpolated between them.
struct MovingSphere {
  std::function<Eigen::Vector3d(double t_s)> position_m;
  double radius_m = 0.0366;
  Eigen::Vector3f albedo{0.85f, 0.85f, 0.82f};
  int instance_id = 0;  // for ID buffers and ground truth; not used for shading
};

// Renders the stadium with moving spheres through a Camera, with motion blur
// over each row's exposure (rolling shutter included) and the camera's lens
// distortion. Deterministic: the same (options, seed, camera, frame, movers)
// give the same bytes whatever num_threads is. Not thread-safe: one caller at
// a time (it caches backgrounds).
class StadiumRenderer {
 public:
  // Builds the field mesh and its Embree scene; calls both Check()s.
  StadiumRenderer(const StadiumOptions& stadium, const RenderOptions& render, uint64_t seed);
  ~StadiumRenderer();
  StadiumRenderer(StadiumRenderer&&) noexcept;
  StadiumRenderer& operator=(StadiumRenderer&&) noexcept;

  // Frame `frame` of `camera`, CV_8UC3 BGR, 8-bit sRGB, camera.width ×
  // camera.height. Row r integrates over [FrameOpenTime(frame) +
  // rolling_shutter_s · r / height, + shutter_s]. The static background is
  // rendered once per camera (name, size, intrinsics, distortion, pose) and
  // cached (a few cameras); per frame only the screen box swept by the movers
  // is ray-cast with time samples, and every sample that misses the movers
  // takes the cached background value, so pixels away from the movers equal
  // the background exactly. Throws lego::InputError for an invalid camera.
  cv::Mat RenderFrame(const Camera& camera, int frame, const std::vector<MovingSphere>& movers);

  // Same image model by brute force: every pixel casts all spatial × time
  // samples against one scene holding the field and the movers. Equal to
  // RenderFrame up to float rounding; slow, for tests.
  cv::Mat RenderFrameReference(const Camera& camera, int frame,
                               const std::vector<MovingSphere>& movers);

  // The static field without movers (the cached background of RenderFrame).
  cv::Mat RenderBackground(const Camera& camera);

  // Union of all rows' exposures of `frame`: [open of row 0 .. close of the last row].
  static std::pair<double, double> FrameExposureUnion(const Camera& camera, int frame);

  // Number of Embree time steps of each mover per frame (evenly over the
  // exposure union, endpoints included).
  static constexpr int kMotionTimeSteps = 9;

  // The pixel box [x0, x1) × [y0, y1) that RenderFrame ray-casts for `movers`
  // in `frame` (the whole image when a mover is behind or too close to the
  // camera; empty when none can be seen).
  cv::Rect MoverBox(const Camera& camera, int frame, const std::vector<MovingSphere>& movers) const;

  const StadiumMesh& mesh() const;
  const StadiumOptions& stadium_options() const;
  const RenderOptions& render_options() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace lego
