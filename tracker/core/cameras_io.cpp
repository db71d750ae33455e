#include "tracker/core/cameras_io.h"

#include <cmath>

#include "tracker/core/json_reader.h"

namespace lego {
namespace {

Camera CameraFromJson(const JsonView& v) {
  if (!v.value().is_object()) {
    throw InputError(v.Where(),
                     std::string("expected a block object, got ") + v.value().type_name());
  }
  v.RequireOnlyKeys({"name", "width_px", "height_px", "K", "distortion", "cam_from_world", "fps",
                     "shutter_s", "clock_offset_s", "clock_offset_known", "rolling_shutter_s"});
  Camera cam;
  cam.name = v.String("name");
  if (cam.name.empty()) v.Fail("name", "expected a non-empty block name");
  cam.width = v.PositiveInt("width_px");
  cam.height = v.PositiveInt("height_px");
  const Eigen::Matrix3d k = v.Matrix3("K");
  cam.fx = k(0, 0);
  cam.fy = k(1, 1);
  cam.cx = k(0, 2);
  cam.cy = k(1, 2);
  if (!(cam.fx > 0) || !(cam.fy > 0)) v.Fail("K", "expected focal lengths fx, fy > 0");
  const auto dist = v.Doubles("distortion", 5);
  for (int i = 0; i < 5; ++i) cam.distortion[i] = dist[i];
  cam.cam_from_world = CamFromWorldFromJson(v.Object("cam_from_world"));
  cam.fps = v.PositiveDouble("fps");
  cam.shutter_s = v.PositiveDouble("shutter_s");
  if (cam.shutter_s > 1.0 / cam.fps + 1e-12) {
    v.Fail("shutter_s", "expected an exposure no longer than the frame interval 1/fps");
  }
  // An unsynchronised block: "clock_offset_known": false, or a null offset.
  const bool null_offset = v.Has("clock_offset_s") && v.value().at("clock_offset_s").is_null();
  cam.clock_offset_s = null_offset ? 0.0 : v.Double("clock_offset_s", 0.0);
  const bool known = v.Bool("clock_offset_known", true);  // read (and checked) either way
  cam.clock_offset_known = known && !null_offset;
  cam.rolling_shutter_s = v.NonNegativeDouble("rolling_shutter_s", 0.0);
  return cam;
}

}  // namespace

Rigid3d CamFromWorldFromJson(const JsonView& pose) {
  pose.RequireOnlyKeys({"rotation_wxyz", "translation_m"});
  const auto q = pose.Doubles("rotation_wxyz", 4);
  const Eigen::Quaterniond rotation(q[0], q[1], q[2], q[3]);
  if (std::abs(rotation.norm() - 1.0) > 1e-6) {
    pose.Fail("rotation_wxyz", "expected a unit quaternion (norm 1 within 1e-6)");
  }
  Rigid3d cam_from_world;
  cam_from_world.rotation = rotation.normalized();
  cam_from_world.translation = pose.Vector3("translation_m");
  return cam_from_world;
}

nlohmann::json CamFromWorldToJson(const Rigid3d& cam_from_world) {
  const Eigen::Quaterniond& q = cam_from_world.rotation;
  const Eigen::Vector3d& t = cam_from_world.translation;
  return {{"rotation_wxyz", {q.w(), q.x(), q.y(), q.z()}},
          {"translation_m", {t.x(), t.y(), t.z()}}};
}

nlohmann::json CameraToJson(const Camera& c) {
  nlohmann::json j = {{"name", c.name},
                      {"width_px", c.width},
                      {"height_px", c.height},
                      {"K", {{c.fx, 0.0, c.cx}, {0.0, c.fy, c.cy}, {0.0, 0.0, 1.0}}},
                      {"distortion", c.distortion},
                      {"cam_from_world", CamFromWorldToJson(c.cam_from_world)},
                      {"fps", c.fps},
                      {"shutter_s", c.shutter_s},
                      {"clock_offset_s", c.clock_offset_s},
                      {"rolling_shutter_s", c.rolling_shutter_s}};
  // Written only when false, so synchronised rigs keep their files as before.
  if (!c.clock_offset_known) j["clock_offset_known"] = false;
  return j;
}

nlohmann::json CamerasToJson(const std::vector<Camera>& cameras, const std::string& play_id) {
  nlohmann::json blocks = nlohmann::json::array();
  for (const auto& c : cameras) blocks.push_back(CameraToJson(c));
  nlohmann::json doc = {{"format", "legotracker.cameras/1"}, {"blocks", blocks}};
  if (!play_id.empty()) doc["play_id"] = play_id;
  return doc;
}

std::vector<Camera> CamerasFromJson(const nlohmann::json& doc, const std::string& file) {
  const JsonView root(doc, file);
  root.RequireFormat("legotracker.cameras/1");
  root.RequireOnlyKeys({"format", "play_id", "blocks"});
  const JsonView blocks = root.Array("blocks");
  if (blocks.Size() == 0) root.Fail("blocks", "expected at least one block");
  std::vector<Camera> cameras;
  for (size_t i = 0; i < blocks.Size(); ++i) {
    cameras.push_back(CameraFromJson(blocks.Element(i)));
    for (size_t j = 0; j + 1 < cameras.size(); ++j) {
      if (cameras[j].name == cameras.back().name) {
        blocks.Element(i).Fail(
            "name", "expected a unique block name, \"" + cameras.back().name + "\" appears twice");
      }
    }
  }
  return cameras;
}

std::vector<Camera> ReadCamerasFile(const std::string& path) {
  return CamerasFromJson(ReadJsonFile(path), path);
}

std::vector<Camera> ReadCamerasFile(const std::string& path, std::string* play_id) {
  const nlohmann::json doc = ReadJsonFile(path);
  std::vector<Camera> cameras = CamerasFromJson(doc, path);
  if (play_id) *play_id = JsonView(doc, path).String("play_id", "");
  return cameras;
}

const Camera* FindCamera(const std::vector<Camera>& cameras, const std::string& name) {
  for (const auto& c : cameras) {
    if (c.name == name) return &c;
  }
  return nullptr;
}

}  // namespace lego
