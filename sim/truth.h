#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sim/ball_flight.h"
#include "sim/scene.h"
#include "tracker/core/pitchfx_model.h"

namespace lego {

// The ball as block `b` sees it in one frame.
struct BallFrameTruth {
  int frame = 0;
  double time_mid_s = 0;            // mid-exposure of the rows the ball lies on
  Eigen::Vector3d position_m{0, 0, 0};  // at time_mid_s
  Eigen::Vector2d pixel{0, 0};      // projected centre at time_mid_s
  Eigen::Vector2d streak_start_px{0, 0};  // projected centre when the exposure opens
  Eigen::Vector2d streak_end_px{0, 0};    // ... and when it closes
  double radius_px = 0;             // projected ball radius at time_mid_s
  bool in_front = false;            // centre in front of the camera
  bool in_image = false;            // centre inside the image
  bool in_flight = false;           // whole exposure between release and catch
};

struct BlockTruth {
  std::string name;
  int frame_count = 0;
  int release_frame = -1;         // frame whose exposure interval contains the release
  int plate_crossing_frame = -1;  // ... the crossing of y = 0.4318 m
  std::vector<BallFrameTruth> frames;
};

// Ground truth of one rendered play ("legotracker.truth/1").
struct Truth {
  std::string scene_file;
  uint64_t seed = 0;
  std::string pitch_type;
  double release_time_s = 0;
  Eigen::Vector3d release_m{0, 0, 0};
  Eigen::Vector3d release_velocity_m_s{0, 0, 0};
  double release_speed_m_s = 0;
  double spin_rpm = 0;
  double plate_crossing_time_s = 0;
  double catch_time_s = 0;
  double ball_radius_m = 0;
  PitchFx9 pitchfx;  // nine-parameter fit of the true flight, y0 = 50 ft to the plate
  std::vector<BlockTruth> blocks;
};

// Projects the simulated flight into every block of the scene.
Truth ComputeTruth(const Scene& scene, const BallFlight& flight);

nlohmann::json TruthToJson(const Truth& truth);
Truth TruthFromJson(const nlohmann::json& doc, const std::string& file);
Truth ReadTruthFile(const std::string& path);

}  // namespace lego
