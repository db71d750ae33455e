#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <memory>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "sim/people/body_primitives.h"
#include "sim/render/camera_jitter.h"
#include "sim/render/sensor_model.h"
#include "sim/scene/render_options.h"
#include "sim/scene/stadium_geometry.h"
#include "tracker/core/camera.h"

namespace lego {

// Auxiliary ground truth of one frame (StadiumRenderer::RenderAux).
struct AuxFrame {
  // CV_32FC1: distance in metres along the ray through the pixel centre (from
  // the camera centre to the first surface: field, stands or mover) at the
  // row's mid-exposure time, with the row's jitter; +infinity for sky.
  cv::Mat depth_m;
  // CV_32SC1: instance_id of the mover that ray meets first, -1 for field or sky
  // (the same as RenderInstanceIds).
  cv::Mat instance_id;
  // CV_32FC1 in [0, 1]: the share of the pixel's spatial × time samples (the
  // very rays and times RenderFrame integrates) whose first hit is a mover
  // with instance_id == coverage_instance_id.
  cv::Mat coverage;
};

// What hides a world point from a camera (PointVisibility::occluder).
enum class Occluder : uint8_t {
  kNone,    // nothing: the point is not occluded
  kField,   // the static stadium (ground, mound, walls, stands)
  kSphere,  // a MovingSphere
  kBody,    // a MovingBody (possibly the point's own body)
};

// Answer of StadiumRenderer::PointsVisible for one world point.
struct PointVisibility {
  // The point is in front of the camera and its pixel lies inside the image.
  bool in_view = false;
  // Something lies on the segment camera centre -> point, closer than
  // (distance - self_radius_m - kVisibilitySlackM).
  bool occluded = false;
  // What occludes it (kNone unless occluded).
  Occluder occluder = Occluder::kNone;
  // Index into the spheres or bodies argument and that mover's instance_id
  // (-1 unless occluder is kSphere or kBody).
  int occluder_index = -1;
  int occluder_instance_id = -1;
  // Distance from the camera centre to the point and to the first hit
  // (infinity when nothing was hit before the point).
  double distance_m = 0;
  double hit_distance_m = 0;

  bool visible() const { return in_view && !occluded; }
};

// Wall time RenderFrame spent in each of its stages (seconds) and how much it
// ray-cast, summed over the frames since construction or ResetStageStats():
// where a frame's time goes, for `legotracker bench`. Measuring costs a few
// clock reads and counter updates per frame.
struct RenderStageStats {
  int frames = 0;
  double motion = 0;      // sampling the movers at the motion time steps
  double boxes = 0;       // screen boxes of the primitives and their shadows, region
  double background = 0;  // copying (jitter: warping and partly casting) the cached background
  double scene = 0;       // the movers' Embree scene, hulls and time-sample map
  double rays = 0;        // ray-casting the mover region
  double sensor = 0;      // sensor model and 8-bit encoding
  // Pixels in the mover region (the union of the mover boxes), and of their
  // spatial samples those whose ray meets the movers' static hull (or whose
  // ground point's sun ray does) and so get time rays.
  double region_pixels = 0;
  double hull_samples = 0;
  double total() const { return motion + boxes + background + scene + rays + sensor; }
};

// Renders the stadium with moving spheres and bodies through a Camera, with
// motion blur over each row's exposure (rolling shutter included) and the
// camera's lens distortion. Deterministic: the same (options, seed, camera,
// frame, movers) give the same bytes whatever num_threads is. Not
// thread-safe: one caller at a time (it caches backgrounds).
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
  // cached (a few cameras); per frame only the pixels of MoverBoxes (the
  // screen boxes swept by each mover primitive) are ray-cast, and of those
  // only the samples whose ray meets a static hull of everything the movers
  // sweep get time rays, and with mover shadows those whose ground point's
  // ray toward the sun meets it get one shadow ray (at the sample's middle
  // time stratum); every other sample takes the cached background value, so
  // pixels away from the movers and their shadows equal the background
  // exactly. Where movers hardly move, fewer time rays are cast
  // (RenderOptions::motion_px_per_time_sample); with that option 0 the image
  // equals RenderFrameReference byte for byte (up to exact ties between two
  // surfaces at the same distance). Throws lego::InputError for an
  // invalid camera (size, focal lengths, fps, shutter) or body (see
  // MovingBody) and EmbreeError if Embree fails.
  cv::Mat RenderFrame(const Camera& camera, int frame, const std::vector<MovingSphere>& spheres,
                      const std::vector<MovingBody>& bodies);
  cv::Mat RenderFrame(const Camera& camera, int frame, const std::vector<MovingSphere>& spheres);

  // Turns the effects of every camera named `camera_name` on or off (all off
  // until set). They apply to RenderFrame, RenderFrameReference,
  // RenderInstanceIds and RenderAux; RenderBackground stays the nominal
  // camera's noiseless background, MoverBoxes the nominal camera's boxes.
  // Throws lego::InputError for invalid options (CameraEffects::Check).
  // With jitter, RenderFrame resamples the cached background through each
  // row's rotation (RenderOptions::exact_jitter_background: ray-casts it per
  // frame through the jittered rows instead, byte-equal to the reference but
  // slower) and pads the mover boxes by the jitter's largest image
  // displacement in that frame.
  void SetCameraEffects(const std::string& camera_name, const CameraEffects& effects);
  const CameraEffects& camera_effects(const std::string& camera_name) const;
  // The camera row `row` of frame `frame` is exposed through: `camera` rotated
  // about its centre by its jitter at the row's mid-exposure time (`camera`
  // itself without jitter).
  Camera JitteredRowCamera(const Camera& camera, int frame, int row) const;
  // All rows' cameras of frame `frame` (JitteredRowCamera of each row), or
  // empty when `camera` has no jitter (or none in this frame).
  std::vector<Camera> JitteredRowCameras(const Camera& camera, int frame) const;

  // Depth, instance id and the coverage of one instance (the ball) of frame
  // `frame`, with the camera's jitter (see AuxFrame). Throws like RenderFrame.
  AuxFrame RenderAux(const Camera& camera, int frame, const std::vector<MovingSphere>& spheres,
                     const std::vector<MovingBody>& bodies, int coverage_instance_id);

  // Same image model by brute force: every pixel casts all spatial × time
  // samples against one scene holding the field and the movers. Slow, for tests.
  cv::Mat RenderFrameReference(const Camera& camera, int frame,
                               const std::vector<MovingSphere>& spheres,
                               const std::vector<MovingBody>& bodies);
  cv::Mat RenderFrameReference(const Camera& camera, int frame,
                               const std::vector<MovingSphere>& spheres);

  // The static field without movers (the cached background of RenderFrame).
  cv::Mat RenderBackground(const Camera& camera);

  // CV_32SC1 camera.height × camera.width: the instance_id of the mover that
  // the ray through each pixel centre meets first at its row's mid-exposure
  // (field and stands occlude), -1 where it meets the field or the sky.
  // Throws like RenderFrame.
  cv::Mat RenderInstanceIds(const Camera& camera, int frame,
                            const std::vector<MovingSphere>& spheres,
                            const std::vector<MovingBody>& bodies) const;

  // Ground-truth visibility of world points at scene time t_s, which must lie
  // in FrameExposureUnion(camera, frame) (else lego::InputError). The movers
  // are the very geometry RenderFrame uses for that frame (kMotionTimeSteps,
  // interpolated at t_s) together with the field. A point is occluded when the
  // ray from the camera centre toward it first meets a surface closer than
  // distance - self_radius_m[i] - kVisibilitySlackM: pass the radius of the
  // capsule the point lies in (a joint inside its limb), 0 for a surface
  // point. A point is still occluded by its own body beyond that tolerance,
  // e.g. an elbow seen along the forearm. self_radius_m must be as long as
  // points (else lego::InputError).
  std::vector<PointVisibility> PointsVisible(const Camera& camera, int frame, double t_s,
                                             const std::vector<Eigen::Vector3d>& points,
                                             const std::vector<double>& self_radius_m,
                                             const std::vector<MovingSphere>& spheres,
                                             const std::vector<MovingBody>& bodies) const;
  // PointsVisible of the same points from several cameras that expose frame
  // `frame` over the same interval (same fps, shutter, clock offset and
  // rolling shutter; else lego::InputError naming the camera): the movers'
  // scene is built once for all of them. Result [camera][point].
  std::vector<std::vector<PointVisibility>> PointsVisibleFromCameras(
      const std::vector<Camera>& cameras, int frame, double t_s,
      const std::vector<Eigen::Vector3d>& points, const std::vector<double>& self_radius_m,
      const std::vector<MovingSphere>& spheres, const std::vector<MovingBody>& bodies) const;
  // Height (z, metres) of the static stadium's top surface above (x, y):
  // the field, a wall top or a stand tier; 0 where nothing was built.
  // Throws InputError for a non-finite x or y.
  double SurfaceHeightAt(double x_m, double y_m) const;
  // Extra tolerance of PointsVisible on top of self_radius_m.
  static constexpr double kVisibilitySlackM = 0.005;

  // Union of all rows' exposures of `frame`: [open of row 0 .. close of the last row].
  static std::pair<double, double> FrameExposureUnion(const Camera& camera, int frame);

  // Number of Embree time steps of each mover per frame (evenly over the
  // exposure union, endpoints included).
  static constexpr int kMotionTimeSteps = 9;

  // The pixel boxes [x0, x1) × [y0, y1), clipped to the image and non-empty,
  // whose union RenderFrame ray-casts: one per mover primitive (sphere or
  // capsule) and motion time step interval, each holding everything that
  // primitive can cover in that interval (a single one for the whole
  // exposure when the primitive moves less than half its radius in it), and
  // with mover shadows a second one
  // holding everything its shadow can cover on the ground-level field. A single whole-image box
  // when a mover comes behind or too close to the camera; none when nothing can be seen.
  std::vector<cv::Rect> MoverBoxes(const Camera& camera, int frame,
                                   const std::vector<MovingSphere>& spheres,
                                   const std::vector<MovingBody>& bodies) const;
  // The bounding box of MoverBoxes (empty when there are none).
  cv::Rect MoverBox(const Camera& camera, int frame, const std::vector<MovingSphere>& spheres,
                    const std::vector<MovingBody>& bodies = {}) const;

  // RenderFrame's time per stage since construction or the last reset.
  const RenderStageStats& stage_stats() const;
  void ResetStageStats();

  const StadiumMesh& mesh() const;
  const StadiumOptions& stadium_options() const;
  const RenderOptions& render_options() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace lego
