#pragma once

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

namespace lego {

// A named camera placement a scene block can start from ("preset" in a
// block, see docs/formats.md): where the camera stands, what it looks at, and
// the sensor it has. World frame as everywhere (origin at the plate's rear
// point, +x first-base side, +y toward the pitcher, +z up; metres).
struct CameraPreset {
  std::string name;
  std::string description;
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d look_at_m = Eigen::Vector3d::Zero();
  double hfov_deg = 40;
  int width_px = 960;
  int height_px = 540;
  double fps = 30;
  double shutter_s = 1.0 / 60;
  std::array<double, 5> distortion{0, 0, 0, 0, 0};
};

// The presets, in a fixed order:
// - center_field: the broadcast view from the centre-field stands over the
//   pitcher's shoulder onto the plate (the paper's pose data), a long lens,
//   30 fps with a long exposure; the crowd behind home is the background.
// - high_side: the paper's high side view of the infield from the third-base
//   upper deck, 30 fps; the background of the pitch is grass.
// - high_home, high_first: PITCHf/x-style cameras high behind home and high
//   on the first-base side, 120 fps (the default scene's two blocks).
// - pitcher_side, batter_side: close Legotracker blocks on the field beside
//   the pitcher (third-base side of the mound) and beside the batter (first-
//   base side, in foul ground), 240 fps, 1 ms exposure.
// Every preset sees the plate and the rubber inside its image.
const std::vector<CameraPreset>& CameraPresets();

// The preset called `name`, or nullptr.
const CameraPreset* FindCameraPreset(const std::string& name);

// "center_field", "high_side", … quoted and comma-separated, for messages.
std::string CameraPresetNames();

}  // namespace lego
