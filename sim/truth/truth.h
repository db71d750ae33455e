#pragma once

#include <Eigen/Core>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "sim/scene/play.h"
#include "sim/scene/scene.h"
#include "sim/truth/truth_records.h"

namespace lego {

// For each world point, whether the camera sees it at scene time t in frame
// `frame`: the first hit along the ray lies no closer than the point minus its
// own body radius. Given by the renderer, which knows the geometry.
using VisibilityFn = std::function<std::vector<bool>(const Camera& camera, int frame, double t_s,
                                                     const std::vector<Eigen::Vector3d>& points,
                                                     const std::vector<double>& self_radius_m)>;

// The cameras the rows of frame `frame` are exposed through (one per row,
// the camera rotated by its jitter), or empty when the block has no jitter.
// Given by the renderer (StadiumRenderer::JitteredRowCameras).
using RowCamerasFn = std::function<std::vector<Camera>(const Camera& camera, int frame)>;

// Nine-parameter fit of the true flight from y0 = 50 ft to the plate front,
// sampled every millisecond: what PITCHf/x would report with perfect data.
// nullopt when the flight never spans that interval.
std::optional<PitchFx9> FitTruePitchFx(const BallFlight& flight);

// Projects the play into every block of the scene. Without `visibility` no
// joint is marked occluded. With `row_cameras`, every pixel position (ball,
// streak ends, joints, bat, glove) is where the point appears in the jittered
// image: projected through the camera of the row it lands on.
Truth ComputeTruth(const Scene& scene, const Play& play, const VisibilityFn& visibility = {},
                   const RowCamerasFn& row_cameras = {});

nlohmann::json TruthToJson(const Truth& truth);
Truth TruthFromJson(const nlohmann::json& doc, const std::string& file);
Truth ReadTruthFile(const std::string& path);

}  // namespace lego
