#include "eval/place/placement_spec.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "sim/scene/scene.h"
#include "tests/support/test_util.h"
#include "tracker/core/units.h"

namespace lego {
namespace {

using ::testing::HasSubstr;

nlohmann::json SmallSpec() {
  return nlohmann::json::parse(R"({
    "format": "legotracker.placement/1",
    "plays": {"family": "default", "seed": 3, "count": 2},
    "mounts": [{"name": "g", "grid": {"x_m": [-10, 10], "y_m": [-30, -20], "step_m": 5},
                "heights_m": [5, 12]}],
    "cameras": [{"name": "zoom", "width_px": 640, "height_px": 360,
                 "hfov_range_deg": [5, 70], "fps": 120, "shutter_s": 0.002}]
  })");
}

std::string SpecError(const nlohmann::json& doc) {
  return lego::testing::InputErrorText([&] { PlacementSpecFromJson(doc, "p.json"); });
}

// Oracle: a 5 x 3 grid with two absolute heights is 30 points; above a
// surface z = x / 10 the heights follow it; a minimum surface height drops
// the points below it.
TEST(PlacementSpec, MountPointsOfGridsAndLists) {
  const PlacementSpec spec = PlacementSpecFromJson(SmallSpec(), "p.json");
  const auto flat = [](double, double) { return 0.0; };
  EXPECT_EQ(MountPoints(spec.mounts[0], flat).size(), 30u);
  MountRegion above = spec.mounts[0];
  above.heights_m.clear();
  above.heights_above_surface_m = {3};
  above.min_surface_height_m = 0.4;
  const auto sloped = [](double x, double) { return x / 10; };
  const auto points = MountPoints(above, sloped);
  ASSERT_EQ(points.size(), 6u);  // x = 5 and 10 only (surface 0.5, 1.0)
  for (const Eigen::Vector3d& p : points) {
    EXPECT_GE(p.x(), 5);
    EXPECT_NEAR(p.z(), p.x() / 10 + 3, 1e-12);
  }
  MountRegion list;
  list.points_m = {{1, 2, 3}, {4, 5, 6}};
  list.points_have_z = true;
  EXPECT_EQ(MountPoints(list, flat), list.points_m);
}

// Oracle: with the pose fixed, the narrowest zoom puts the framing point
// that binds exactly on the margin's edge (|u - cx| = (1 - m) w / 2 or
// |v - cy| = (1 - m) h / 2) and every other inside; a range too narrow for
// that fails; a fixed lens keeps its field of view.
TEST(PlacementSpec, TheZoomFramesThePointsAtTheMargin) {
  const PlacementSpec spec = PlacementSpecFromJson(SmallSpec(), "p.json");
  const PlacementCameraModel& zoom = spec.cameras[0];
  const auto cam = AimedCamera(spec, zoom, {8, -25, 12}, "z");
  ASSERT_TRUE(cam.has_value());
  double worst = 0;
  for (const Eigen::Vector3d& p : spec.frame_points_m) {
    const Eigen::Vector3d q = cam->cam_from_world * p;
    const double u = cam->fx * q.x() / q.z(), v = cam->fy * q.y() / q.z();
    worst = std::max({worst, std::abs(u) / (0.5 * cam->width * (1 - spec.frame_margin)),
                      std::abs(v) / (0.5 * cam->height * (1 - spec.frame_margin))});
  }
  EXPECT_NEAR(worst, 1.0, 1e-9);
  PlacementCameraModel narrow = zoom;
  narrow.hfov_range_deg = std::array<double, 2>{5, 6};
  EXPECT_FALSE(AimedCamera(spec, narrow, {8, -25, 12}, "n").has_value());
  PlacementCameraModel fixed = zoom;
  fixed.hfov_range_deg.reset();
  fixed.hfov_deg = 33;
  const auto f = AimedCamera(spec, fixed, {8, -25, 12}, "f");
  ASSERT_TRUE(f.has_value());
  EXPECT_NEAR(2 * std::atan(0.5 * f->width / f->fx) * 180 / kPi, 33, 1e-9);
}

// A candidate written as a scene block parses back into the same camera.
TEST(PlacementSpec, CandidateBlocksParseAsTheSameCamera) {
  const PlacementSpec spec = PlacementSpecFromJson(SmallSpec(), "p.json");
  PlacementCandidate c;
  c.camera = *AimedCamera(spec, spec.cameras[0], {8, -25, 12}, "x");
  c.camera.cam_from_world = RollAboutOpticalAxis(c.camera.cam_from_world, 20);
  nlohmann::json scene = spec.family_doc;
  scene["blocks"] = {CandidateBlockJson(spec, c, "block1")};
  const Camera back = ParseScene(scene, "s.json").blocks.at(0);
  for (const Eigen::Vector3d& p :
       {Eigen::Vector3d(0, 18.44, 2), Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(3, 9, 1)}) {
    EXPECT_NEAR((*back.ProjectToPixel(p) - *c.camera.ProjectToPixel(p)).norm(), 0, 1e-6);
  }
}

TEST(PlacementSpec, BadSpecsNameTheField) {
  nlohmann::json doc = SmallSpec();
  doc["mounts"][0]["points_m"] = {{1, 2}};
  EXPECT_THAT(SpecError(doc), HasSubstr("p.json:/mounts/0/grid"));
  doc = SmallSpec();
  doc["mounts"][0].erase("heights_m");
  EXPECT_THAT(SpecError(doc), HasSubstr("/mounts/0/heights_m"));
  doc = SmallSpec();
  doc["cameras"][0]["hfov_deg"] = 30;
  EXPECT_THAT(SpecError(doc), HasSubstr("/cameras/0/hfov_deg"));
  doc = SmallSpec();
  doc["cameras"][0]["shutter_s"] = 0.1;
  EXPECT_THAT(SpecError(doc), HasSubstr("/cameras/0/shutter_s"));
  doc = SmallSpec();
  doc["objective"] = {{"metric", "speed"}};
  EXPECT_THAT(SpecError(doc), HasSubstr("/objective/metric"));
  doc = SmallSpec();
  doc["mounts"][0]["grid"]["step_m"] = 0.001;
  EXPECT_THAT(SpecError(doc), HasSubstr("/mounts/0/grid/step_m"));
  doc = SmallSpec();
  doc["aim"] = {{"frame_points_m", {{1, 2}}}};
  EXPECT_THAT(SpecError(doc), HasSubstr("/aim/frame_points_m/0"));
  doc = SmallSpec();
  doc["blockz"] = 2;
  EXPECT_THAT(SpecError(doc), HasSubstr("blockz"));
  doc = SmallSpec();
  doc["plays"]["family"] = "no_such_family.json";
  EXPECT_THAT(SpecError(doc), HasSubstr("/plays/family"));
}

}  // namespace
}  // namespace lego
