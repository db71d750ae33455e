#include "sim/scene/camera_presets.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "sim/scene/scene.h"
#include "tests/support/test_util.h"
#include "tracker/core/input_error.h"
#include "tracker/core/units.h"

namespace lego {
namespace {

using ::lego::testing::InputErrorText;
using ::testing::HasSubstr;

// A scene whose single block is {"preset": name} plus `extra` keys.
nlohmann::json PresetScene(const std::string& name, const nlohmann::json& extra = {}) {
  nlohmann::json doc = nlohmann::json::parse(R"({
    "format": "legotracker.scene/1",
    "duration_s": 0.9,
    "pitch": {"release_time_s": 0.25, "release_m": [-0.5, 16.7, 1.8],
              "release_speed_mph": 92, "spin_rpm": 2200, "plate_target_m": [0.0, 0.8]}
  })");
  nlohmann::json block = {{"preset", name}};
  for (const auto& [k, v] : extra.items()) block[k] = v;
  doc["blocks"] = nlohmann::json::array({block});
  return doc;
}

Camera PresetCamera(const std::string& name) {
  return ParseScene(PresetScene(name), "presets.json").blocks.at(0);
}

// Pixel of p, required to lie inside the image with a 3 % margin.
Eigen::Vector2d InsideImage(const Camera& cam, const Eigen::Vector3d& p, const std::string& what) {
  const auto px = cam.ProjectToPixel(p);
  EXPECT_TRUE(px.has_value()) << cam.name << ": " << what << " behind the camera";
  if (!px) return Eigen::Vector2d::Zero();
  const double mx = 0.03 * cam.width, my = 0.03 * cam.height;
  EXPECT_GT(px->x(), mx) << cam.name << ": " << what;
  EXPECT_LT(px->x(), cam.width - 1 - mx) << cam.name << ": " << what;
  EXPECT_GT(px->y(), my) << cam.name << ": " << what;
  EXPECT_LT(px->y(), cam.height - 1 - my) << cam.name << ": " << what;
  return *px;
}

const Eigen::Vector3d kPlate(0, 0.2159, 0.012);
const Eigen::Vector3d kRubber(0, 18.52, 0.254);

// The far views see plate and rubber, each on the side its placement implies:
// looking from centre field toward home the nearer rubber lies below the
// plate; from behind home the plate lies below the rubber; from the
// first-base side (looking toward -x, image right = +y) the rubber is right
// of the plate, from the third-base side (image right = -y) left of it.
TEST(CameraPresets, FarViewsSeePlateAndRubberOnTheExpectedSide) {
  {
    const Camera c = PresetCamera("center_field");
    const Eigen::Vector2d plate = InsideImage(c, kPlate, "plate");
    const Eigen::Vector2d rubber = InsideImage(c, kRubber, "rubber");
    EXPECT_GT(rubber.y(), plate.y());
    // The batter's head (1.9 m, beside the plate) is seen too.
    InsideImage(c, {-0.9, 0.3, 1.9}, "right-handed batter's head");
    InsideImage(c, {0.9, 0.3, 1.9}, "left-handed batter's head");
  }
  {
    const Camera c = PresetCamera("high_home");
    EXPECT_GT(InsideImage(c, kPlate, "plate").y(), InsideImage(c, kRubber, "rubber").y());
  }
  {
    const Camera c = PresetCamera("high_first");
    EXPECT_LT(InsideImage(c, kPlate, "plate").x(), InsideImage(c, kRubber, "rubber").x());
    // Also a pitcher reaching back 1.3 m behind the rubber with his arm
    // (the old framing cut him at the right edge), and the umpire.
    InsideImage(c, {0.3, 19.8, 2.0}, "pitcher's hand reaching back");
    InsideImage(c, {0.0, -1.6, 1.8}, "umpire's head");
  }
  {
    const Camera c = PresetCamera("high_side");
    EXPECT_GT(InsideImage(c, kPlate, "plate").x(), InsideImage(c, kRubber, "rubber").x());
  }
}

// The close blocks see their player from head to foot.
TEST(CameraPresets, CloseBlocksSeeTheirPlayer) {
  {
    const Camera c = PresetCamera("pitcher_side");
    InsideImage(c, kRubber, "rubber");
    InsideImage(c, {0, 18.5, 2.45}, "pitcher's head on the rubber");
    InsideImage(c, {0, 17.0, 0.1}, "stride foot");
    EXPECT_LT((c.CenterInWorld() - kRubber).norm(), 12);
  }
  {
    const Camera c = PresetCamera("batter_side");
    InsideImage(c, kPlate, "plate");
    for (double x : {-0.9, 0.9}) {
      InsideImage(c, {x, 0.2, 2.0}, "batter's head");
      InsideImage(c, {x, 0.2, 0.05}, "batter's feet");
    }
    EXPECT_LT((c.CenterInWorld() - kPlate).norm(), 10);
    // In foul ground (|x| > y), out of the pitch's way.
    EXPECT_GT(std::abs(c.CenterInWorld().x()), c.CenterInWorld().y());
  }
}

// Keys given beside a preset override it; the rest comes from the preset.
TEST(CameraPresets, KeysOverrideThePreset) {
  const Camera plain = PresetCamera("high_home");
  const CameraPreset* p = FindCameraPreset("high_home");
  ASSERT_NE(p, nullptr);
  EXPECT_EQ(plain.name, "high_home");
  EXPECT_EQ(plain.width, p->width_px);
  EXPECT_DOUBLE_EQ(plain.fps, p->fps);
  EXPECT_DOUBLE_EQ(plain.shutter_s, p->shutter_s);
  EXPECT_NEAR((plain.CenterInWorld() - p->position_m).norm(), 0, 1e-9);
  // hfov from the focal length: fx = (w/2) / tan(hfov/2).
  EXPECT_NEAR(plain.fx, 0.5 * p->width_px / std::tan(0.5 * p->hfov_deg * kPi / 180), 1e-6);
  EXPECT_EQ(plain.distortion, p->distortion);

  const Camera c =
      ParseScene(
          PresetScene("high_home",
                      {{"name", "hh2"}, {"width_px", 320}, {"height_px", 180}, {"fps", 500}}),
          "s.json")
          .blocks.at(0);
  EXPECT_EQ(c.name, "hh2");
  EXPECT_EQ(c.width, 320);
  EXPECT_DOUBLE_EQ(c.fps, 500);
  // The preset's 2 ms exposure shrinks to the 500 fps frame interval.
  EXPECT_DOUBLE_EQ(c.shutter_s, 1.0 / 500);
  EXPECT_NEAR((c.CenterInWorld() - p->position_m).norm(), 0, 1e-9);
}

TEST(CameraPresets, UnknownPresetNamesTheChoices) {
  const std::string e = InputErrorText([] { ParseScene(PresetScene("blimp"), "s.json"); });
  EXPECT_THAT(e, HasSubstr("/blocks/0/preset"));
  EXPECT_THAT(e, HasSubstr("center_field"));
  EXPECT_THAT(e, HasSubstr("blimp"));
}

TEST(CameraPresets, EveryPresetIsValid) {
  EXPECT_EQ(CameraPresets().size(), 6u);
  for (const CameraPreset& p : CameraPresets()) {
    EXPECT_EQ(FindCameraPreset(p.name), &p);
    EXPECT_GE(p.fps, 30);
    EXPECT_LE(p.fps, 1000);
    EXPECT_LE(p.shutter_s, 1.0 / p.fps);
    EXPECT_NO_THROW(PresetCamera(p.name)) << p.name;
  }
}

}  // namespace
}  // namespace lego
