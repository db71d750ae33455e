#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "eval/place/detection_error_model.h"
#include "tracker/core/camera.h"

namespace lego {

// Where blocks may be mounted: a grid of points over a box of the ground
// plan, or a list of points. Heights are absolute (z, metres) or above the
// stadium's surface under the point (ground, wall top or stand tier).
struct MountRegion {
  std::string name;
  // Grid: x in [x_m[0], x_m[1]], y in [y_m[0], y_m[1]], every step_m.
  std::optional<std::array<double, 2>> x_m, y_m;
  double step_m = 0;
  // Explicit points [x, y] (with heights below) or [x, y, z] (absolute).
  std::vector<Eigen::Vector3d> points_m;
  bool points_have_z = false;
  std::vector<double> heights_m;                // absolute z
  std::vector<double> heights_above_surface_m;  // above the surface under the point
  // Keep only points whose surface lies at least this high (e.g. 1 m: the
  // stands, not the field); 0 keeps all.
  double min_surface_height_m = 0;
};

// A camera model a block may use. The lens is fixed (hfov_deg) or a zoom
// range (hfov_range_deg): then each mount gets the narrowest field of view in
// the range that holds every framing point with the margin.
struct PlacementCameraModel {
  std::string name;
  int width_px = 960;
  int height_px = 540;
  std::optional<double> hfov_deg;
  std::optional<std::array<double, 2>> hfov_range_deg;
  double fps = 120;
  double shutter_s = 0.002;
  double rolling_shutter_s = 0;
  std::array<double, 5> distortion{0, 0, 0, 0, 0};
  double roll_deg = 0;
  // Copied verbatim into the blocks `place` writes (scene keys, checked when
  // a scene is parsed).
  nlohmann::json effects, calibration_error;
};

// What a layout is judged by.
enum class PlacementObjective {
  kReleaseSpeed,   // RMS release-speed error of the multi-block fit, mph
  kPlateLocation,  // RMS plate-crossing error, inches
};

// A `place` spec ("legotracker.placement/1", docs/formats.md).
struct PlacementSpec {
  std::string file;
  // The plays: a scene family sampled count times with seed (the embedded
  // default scene when family is "default").
  std::string family = "default";
  nlohmann::json family_doc;  // the family as read
  uint64_t seed = 18;
  int count = 20;
  int blocks = 2;
  std::vector<MountRegion> mounts;
  std::vector<PlacementCameraModel> cameras;
  // Every block looks at look_at_m; a zoom lens frames frame_points_m with
  // margin (a share of the image half-width and half-height kept free).
  Eigen::Vector3d look_at_m{0.0, 9.2, 1.0};
  std::vector<Eigen::Vector3d> frame_points_m{{0.0, 18.44, 2.3}, {0.0, -0.6, 0.2}};
  double frame_margin = 0.15;
  PlacementObjective objective = PlacementObjective::kReleaseSpeed;
  // A layout is feasible when the fit is expected on at least this share of
  // the plays (every block with min_detections expected detections).
  double min_fit_share = 0.9;
  double min_detections = 6;
  // And the best block's mean share of the pitcher's (first movement) and
  // the batter's (events, bat) body joints visible at least these.
  double min_pitcher_coverage = 0;
  double min_batter_coverage = 0;
  // Mounts of one layout at least this far apart.
  double min_separation_m = 3;
  // How many ranked layouts to write, and how different each must be from
  // every better one: some block more than rank_separation_m from its match.
  int top = 10;
  double rank_separation_m = 10;
  // The 2D model; the compiled-in one unless the spec names a file.
  DetectionErrorModel detection_errors;
  std::string detection_errors_source = "compiled in";
};

// Reads and checks a spec; every error names the file, JSON path and what
// was expected (InputError).
PlacementSpec PlacementSpecFromJson(const nlohmann::json& doc, const std::string& file);
PlacementSpec LoadPlacementSpec(const std::string& path);

// A candidate block: a mount point with a camera model, aimed and zoomed.
struct PlacementCandidate {
  int index = 0;
  std::string region;
  int model = 0;  // into PlacementSpec::cameras
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  Camera camera;
};

// The mount points of `region` (grid or list) with their heights; the
// surface height under a point comes from `surface_height_at` (metres; the
// stadium's ground, wall or stand tier).
std::vector<Eigen::Vector3d> MountPoints(
    const MountRegion& region, const std::function<double(double x, double y)>& surface_height_at);

// `model` at `position`, looking at spec.look_at_m, rolled by the model's
// roll, with the model's lens or the narrowest zoom that frames the framing
// points. nullopt when the position is the look-at point, or a zoom cannot
// frame them even at its widest.
std::optional<Camera> AimedCamera(const PlacementSpec& spec, const PlacementCameraModel& model,
                                  const Eigen::Vector3d& position, const std::string& name);

// A block as a scene's "blocks" entry: cam_from_world, K (the zoom), the
// model's sensor, timing, effects and calibration error.
nlohmann::json CandidateBlockJson(const PlacementSpec& spec, const PlacementCandidate& candidate,
                                  const std::string& name);

}  // namespace lego
