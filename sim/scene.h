#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "sim/air_density.h"
#include "sim/ball_flight.h"
#include "sim/calibration_error.h"
#include "sim/pitch_launch.h"
#include "sim/play.h"
#include "sim/renderer.h"
#include "sim/stadium_geometry.h"
#include "sim/video_writer.h"
#include "tracker/core/camera.h"

namespace lego {

// A block's "effects" and "calibration_error" (docs/formats.md): everything
// off by default.
struct BlockEffects {
  CameraEffects camera;  // jitter and sensor model, for StadiumRenderer::SetCameraEffects
  std::optional<int> crf;  // this block's H.264 CRF, overriding render.crf
  CalibrationError calibration_error;  // of the camera written to cameras.json
};

// Everything the simulator needs to render one play: a parsed and validated
// "legotracker.scene/1" document (see docs/formats.md).
struct Scene {
  std::string file;      // where it was read from, for messages
  uint64_t seed = 1;     // root of every random stream
  double duration_s = 0; // the scene clock runs over [0, duration_s)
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
  // ("detectors": {"pose": {...}, "objects": {...}}), validated when parsed;
  // read with PoseDetectorOptionsFromJson / ObjectDetectorOptionsFromJson.
  nlohmann::json detectors = nlohmann::json::object();

  // Number of frames block `b` records: every frame whose exposure (all rows)
  // closes before duration_s.
  int FrameCount(size_t block) const;
};

// Parses a scene document; every error names the file, the JSON path and
// what was expected (InputError). A document holding distribution nodes
// (sim/scene_sampling.h) is a family of scenes: it parses as its draw 0, the
// scene `legotracker sample` writes first with the document's own seed.
Scene ParseScene(const nlohmann::json& doc, const std::string& file);
Scene LoadScene(const std::string& path);

// The scene shipped as scenes/default.json, compiled into the binary.
const std::string& EmbeddedDefaultSceneText();

}  // namespace lego
