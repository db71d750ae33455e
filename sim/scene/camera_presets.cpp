#include "sim/scene/camera_presets.h"

namespace lego {

const std::vector<CameraPreset>& CameraPresets() {
  static const std::vector<CameraPreset> presets = [] {
    std::vector<CameraPreset> p(6);
    p[0].name = "center_field";
    p[0].description =
        "broadcast view from the centre-field stands, over the pitcher onto the plate";
    p[0].position_m = {-2.6, 121.0, 6.5};
    p[0].look_at_m = {0.0, 0.0, 1.95};
    p[0].hfov_deg = 5.2;
    p[0].width_px = 1280;
    p[0].height_px = 720;
    p[0].fps = 30;
    p[0].shutter_s = 1.0 / 60;

    p[1].name = "high_side";
    p[1].description = "high side view of the infield from the third-base upper deck";
    p[1].position_m = {-42.0, 12.0, 26.0};
    p[1].look_at_m = {0.0, 9.4, 0.5};
    p[1].hfov_deg = 34.0;
    p[1].width_px = 1280;
    p[1].height_px = 720;
    p[1].fps = 30;
    p[1].shutter_s = 1.0 / 250;

    p[2].name = "high_home";
    p[2].description = "PITCHf/x-style camera high behind home plate";
    p[2].position_m = {0.6, -22.0, 13.0};
    p[2].look_at_m = {0.0, 6.5, 0.2};
    p[2].hfov_deg = 32.0;
    p[2].fps = 120;
    p[2].shutter_s = 0.002;
    p[2].distortion = {-0.05, 0.01, 0, 0, 0};

    p[3].name = "high_first";
    p[3].description = "PITCHf/x-style camera high on the first-base side";
    p[3].position_m = {23.0, 9.1, 9.5};
    p[3].look_at_m = {0.0, 9.1, 0.9};
    p[3].hfov_deg = 52.0;
    p[3].fps = 120;
    p[3].shutter_s = 0.002;
    p[3].distortion = {-0.08, 0.02, 0, 0, 0};

    p[4].name = "pitcher_side";
    p[4].description = "close Legotracker block on the third-base side of the mound";
    p[4].position_m = {-8.5, 15.5, 1.7};
    p[4].look_at_m = {0.0, 18.2, 1.15};
    p[4].hfov_deg = 42.0;
    p[4].fps = 240;
    p[4].shutter_s = 0.001;

    p[5].name = "batter_side";
    p[5].description = "close Legotracker block in foul ground on the first-base side of the plate";
    p[5].position_m = {7.5, 1.5, 1.5};
    p[5].look_at_m = {0.0, -0.1, 1.0};
    p[5].hfov_deg = 46.0;
    p[5].fps = 240;
    p[5].shutter_s = 0.001;
    return p;
  }();
  return presets;
}

const CameraPreset* FindCameraPreset(const std::string& name) {
  for (const CameraPreset& p : CameraPresets()) {
    if (p.name == name) return &p;
  }
  return nullptr;
}

std::string CameraPresetNames() {
  std::string out;
  for (const CameraPreset& p : CameraPresets())
    out += (out.empty() ? "\"" : ", \"") + p.name + "\"";
  return out;
}

}  // namespace lego
