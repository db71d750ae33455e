#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "sim/physics/air_density.h"
#include "sim/physics/ball_flight.h"
#include "sim/physics/pitch_launch.h"
#include "sim/scene/play_spec.h"
#include "sim/scene/render_options.h"
#include "sim/scene/stadium_geometry.h"
#include "sim/sensors/calibration_error.h"
#include "sim/sensors/object_detector_options.h"
#include "sim/sensors/pose_detector_options.h"
#include "tracker/core/camera.h"

namespace lego {

// A block's "effects" and "calibration_error" (docs/formats.md): everything
// off by default.
struct BlockEffects {
  CameraEffects camera;    // jitter and sensor model, for StadiumRenderer::SetCameraEffects
  std::optional<int> crf;  // this block's H.264 CRF, overriding render.crf
  CalibrationError calibration_error;  // of the camera written to cameras.json
};

// Everything the simulator needs to render one play: a parsed and validated
// "legotracker.scene/1" document (see docs/formats.md).
struct Scene {
  std::string file;  // where it was read from, for messages
  // The identity of the concrete play: 16 hex digits of a hash of the
  // concrete scene document (after sampling). Written into truth, cameras and
  // the side files, carried into track.json, so that files of different plays
  // are never scored or drawn together.
  std::string play_id;
  uint64_t seed = 1;      // root of every random stream
  double duration_s = 0;  // the scene clock runs over [0, duration_s)
  Weather weather;
  StadiumOptions stadium;
  PitchSpec pitch;
  // The people of the play; without it the scene is the ball alone.
  std::optional<PlaySpec> play;
  BallFlightOptions flight;
  std::vector<Camera> blocks;
  // One per block, same order.
  std::vector<BlockEffects> block_effects;
  RenderOptions render;
  VideoEncodingOptions video;
  bool png_frames = false;
  // Also write <block>/aux_NNNNNN.exr per frame (render.aux or `render --aux`).
  bool aux_frames = false;
  // Tracker settings a user would pass with --tracker-options; optional.
  nlohmann::json tracker_options = nlohmann::json::object();
  // The simulated pose estimator's and object detector's error models
  // ("detectors": {"pose": {...}, "objects": {...}}); the defaults when absent.
  PoseDetectorOptions pose_detector;
  ObjectDetectorOptions object_detector;

  // Number of frames block `b` records: every frame whose exposure (all rows)
  // closes before duration_s.
  int FrameCount(size_t block) const;
};

// Limits of a scene, checked when it is parsed (before anything is
// allocated for it): a block's name becomes its files' names, so it is 1 to
// kMaxBlockNameLength characters of [A-Za-z0-9_-]; a frame is at most
// kMaxImageSidePx on either side and kMaxImagePixels in all (8K UHD fits).
constexpr size_t kMaxBlockNameLength = 64;
constexpr int kMaxImageSidePx = 8192;
constexpr int64_t kMaxImagePixels = 7680 * 4320;
bool IsSafeBlockName(const std::string& name);

// cam_from_world turned by `roll_deg` about the camera's optical axis
// (clockwise as seen from behind the camera; the scene appears turned
// counter-clockwise in the image). A block's "roll_deg".
Rigid3d RollAboutOpticalAxis(const Rigid3d& cam_from_world, double roll_deg);

// Scene::play_id of a concrete scene document: FNV-1a 64 of its compact dump
// (keys sorted) without "sampled_from", so the same play gives the same id on
// every machine and from whichever file it was sampled.
std::string PlayIdOf(const nlohmann::json& concrete_scene);

// Parses a scene document; every error names the file, the JSON path and
// what was expected (InputError). A document holding distribution nodes
// (sim/scene/scene_sampling.h) is a family of scenes: it parses as its draw 0, the
// scene `legotracker sample` writes first with the document's own seed.
Scene ParseScene(const nlohmann::json& doc, const std::string& file);
Scene LoadScene(const std::string& path);

// The scene shipped as scenes/default.json, compiled into the binary.
const std::string& EmbeddedDefaultSceneText();

}  // namespace lego
