#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "tracker/core/camera.h"
#include "tracker/core/json_reader.h"
#include "tracker/core/rigid3.h"

namespace lego {

// cameras.json (format "legotracker.cameras/1"): everything the tracker may
// know about each block, i.e. what a calibrated real rig provides.
//   {"format": "legotracker.cameras/1",
//    "blocks": [{"name", "width_px", "height_px",
//                "K": [[fx,0,cx],[0,fy,cy],[0,0,1]],
//                "distortion": [k1,k2,p1,p2,k3],
//                "cam_from_world": {"rotation_wxyz": [w,x,y,z], "translation_m": [x,y,z]},
//                "fps", "shutter_s", "clock_offset_s", "rolling_shutter_s",
//                "clock_offset_known" (optional, default true)}]}
// An unsynchronised block says "clock_offset_known": false (or gives
// "clock_offset_s": null); its offset is then estimated by the multi-block fit.
nlohmann::json CameraToJson(const Camera& camera);
// A "cam_from_world" object, {"rotation_wxyz": [w, x, y, z] (unit within
// 1e-6), "translation_m": [x, y, z]}, as cameras.json and scene blocks hold it.
Rigid3d CamFromWorldFromJson(const JsonView& pose);
nlohmann::json CamFromWorldToJson(const Rigid3d& cam_from_world);
// With a `play_id` (a rendered play's Scene::play_id) it is written as
// "play_id"; real rigs have none.
nlohmann::json CamerasToJson(const std::vector<Camera>& cameras, const std::string& play_id = "");

// Parses and validates; errors name the file and JSON path.
std::vector<Camera> ReadCamerasFile(const std::string& path);
// The same, also giving the file's "play_id" ("" when absent).
std::vector<Camera> ReadCamerasFile(const std::string& path, std::string* play_id);
std::vector<Camera> CamerasFromJson(const nlohmann::json& doc, const std::string& file);

// The block named `name`, or nullptr (the pointer is into `cameras`).
const Camera* FindCamera(const std::vector<Camera>& cameras, const std::string& name);

}  // namespace lego
