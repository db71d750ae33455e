#pragma once
// Scene fragments that several tests build scenes from (test-only).
#include <nlohmann/json.hpp>

namespace lego::test {

// One small block behind home plate: 320x180 at 60 fps, named "cam".
inline nlohmann::json SmallHomeBlockJson() {
  return {{"name", "cam"},
          {"position_m", {0.6, -22.0, 13.0}},
          {"look_at_m", {0.0, 5.0, 1.2}},
          {"width_px", 320},
          {"height_px", 180},
          {"hfov_deg", 27},
          {"fps", 60},
          {"shutter_s", 0.004}};
}

}  // namespace lego::test
