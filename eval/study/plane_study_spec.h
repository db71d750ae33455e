#pragma once

// What `legotracker study plane` measures: the plays, the camera
// configurations and the tracker options of the plane-vs-3D study (issue 18),
// read strictly from a legotracker.plane_study_spec/1 file or the built-in
// default.

#include <Eigen/Core>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "tracker/ball/plane_speed.h"

namespace lego {

// One camera configuration: a camera and its mirror image across the plane
// x = 0 (third-base side x < 0, first-base side x > 0), same height, distance,
// lens and frame rate. The plane estimate is made from each camera alone; the
// multi-block fit uses the two together.
struct PlaneStudyConfig {
  std::string name;
  // The camera given; its mirror (-x, y, z) looks at the mirrored target.
  Eigen::Vector3d position_m{-42.0, 12.0, 26.0};
  Eigen::Vector3d look_at_m{0.0, 9.4, 0.5};
  // Horizontal field of view; <= 0: the narrowest one that shows the whole
  // pitch (release to plate, either hand) with a 10 % margin on each side.
  double hfov_deg = 34.0;
  int width_px = 1280;
  int height_px = 720;
  double fps = 30;
  double shutter_s = 1.0 / 250;

  // Throws InputError naming "PlaneStudyConfig.<field>": position_m.x() != 0
  // and every coordinate finite, look_at_m finite and not the position,
  // hfov_deg < 170, width/height in [16, 8192], fps in (0, 10000], shutter_s
  // in [0, 1 / fps].
  void Check() const;
};

struct PlaneStudyOptions {
  // The scene family (a legotracker.scene/1 document with distribution nodes)
  // the plays are sampled from; "" = the embedded scenes/default.json.
  std::string scene_file;
  int plays = 200;
  // "family": the pitcher's hand as the family samples it (the default scene:
  // 72 % right, 28 % left); "right" or "left": every play's pitcher throws
  // with that hand (the family's "/play/pitcher/hand" replaced), e.g. a data
  // set of right-handers only.
  std::string pitcher_hand = "family";
  // The truth both estimates are held against: "release" (|v| at the
  // release, Statcast's release_speed) or "start_50ft" (|v| at 50 ft,
  // PITCHf/x's start_speed). The estimates stay release speeds either way,
  // so "start_50ft" shows what labels of the older kind do to the errors.
  std::string truth_speed = "release";
  uint64_t seed = 1;
  // Standard deviation of the Gaussian noise added to each pixel coordinate.
  double pixel_noise_px = 0.5;
  // The plane estimate's options (the plane itself, the speed range).
  PlaneSpeedOptions plane;
  // The corrective plane_offset_m is searched in [min, max] metres.
  double shift_min_m = -5.0;
  double shift_max_m = 5.0;
  // Bisection stops when the bracket is narrower than this, metres.
  double shift_tolerance_m = 1e-5;
  std::vector<PlaneStudyConfig> configs;

  // Throws InputError naming "PlaneStudyOptions.<field>" (configs[i].<field>
  // for a configuration): plays in [1, 100000], pixel_noise_px finite >= 0,
  // pitcher_hand "family", "right" or "left", shift_min_m < 0 < shift_max_m, shift_tolerance_m > 0,
  // at least one configuration with unique names, plane options valid.
  void Check() const;
};

// The built-in spec (a legotracker.plane_study_spec/1 document): the
// high_side preset of sim/scene/camera_presets.cpp at 30 fps and its mirror,
// plus a sweep of distances, heights and frame rates.
const std::string& DefaultPlaneStudySpecText();

// Reads a legotracker.plane_study_spec/1 document. Keys (all optional except
// "format"): "scene" (path, relative to the spec file's folder), "plays",
// "seed", "pixel_noise_px", "pitcher_hand", "plane_speed" (an object of
// plane_rotation_deg, plane_offset_m, min_speed_mph, max_speed_mph,
// time_speeds_at_midpoint), "shift_search_m" ([min, max]),
// "shift_tolerance_m", "configs" (array of {name, position_m, look_at_m,
// hfov_deg (or "auto"), width_px, height_px, fps, shutter_s}) and "sweep"
// ({distances_m, heights_m, fps: arrays; y_m, look_at_m, width_px,
// height_px, shutter_s}: one configuration per (distance, height, fps) with
// the camera at (-distance, y_m, height) and hfov "auto"). Unknown keys and
// wrong types throw InputError naming `file`, the JSON path and what was
// expected; so does an invalid option (its field).
PlaneStudyOptions ParsePlaneStudySpec(const nlohmann::json& doc, const std::string& file);
PlaneStudyOptions ReadPlaneStudySpec(const std::string& path);

}  // namespace lego
