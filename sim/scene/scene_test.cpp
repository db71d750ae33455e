#include "sim/scene/scene.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include "sim/scene/scene_sampling.h"
#include "tests/support/test_util.h"
#include "tracker/core/input_error.h"
#include "tracker/core/json_reader.h"
#include "tracker/core/units.h"

namespace lego {
namespace {

using ::lego::testing::InputErrorText;

namespace fs = std::filesystem;
using ::testing::HasSubstr;

// scenes/default.json of the source tree: from LEGO_SOURCE_DIR (ctest sets
// it), else beside this source file, else relative to the working directory.
std::string DefaultScenePath() {
  if (const char* dir = std::getenv("LEGO_SOURCE_DIR")) {
    return (fs::path(dir) / "scenes" / "default.json").string();
  }
  const fs::path beside = fs::path(__FILE__).parent_path().parent_path() / "scenes/default.json";
  if (fs::exists(beside)) return beside.string();
  for (const char* rel :
       {"scenes/default.json", "../scenes/default.json", "../../scenes/default.json"}) {
    if (fs::exists(rel)) return rel;
  }
  return "scenes/default.json";
}

// A small valid scene: one block, defaults for everything optional.
nlohmann::json SmallScene() {
  return nlohmann::json::parse(R"({
    "format": "legotracker.scene/1",
    "duration_s": 0.9,
    "pitch": {"release_time_s": 0.25, "release_m": [-0.5, 16.7, 1.8],
              "release_speed_mph": 92, "spin_rpm": 2200, "plate_target_m": [0.0, 0.8]},
    "blocks": [{"name": "cam", "position_m": [0.5, -20, 10], "look_at_m": [0, 5, 1],
                "width_px": 320, "height_px": 180, "hfov_deg": 30,
                "fps": 120, "shutter_s": 0.002}]
  })");
}

std::string ParseError(const nlohmann::json& doc) {
  return InputErrorText([&] { ParseScene(doc, "s.json"); });
}

TEST(Scene, EmbeddedDefaultEqualsShippedFile) {
  const std::string path = DefaultScenePath();
  ASSERT_TRUE(fs::exists(path)) << path;
  const nlohmann::json file_doc = ReadJsonFile(path);
  const nlohmann::json embedded_doc = nlohmann::json::parse(EmbeddedDefaultSceneText());
  EXPECT_EQ(embedded_doc, file_doc);

  // The default is a family of plays (distributions for the pitch type,
  // position, hands, heights, intent); both copies parse as its draw 0.
  ASSERT_TRUE(ContainsDistribution(file_doc));
  const nlohmann::json draw0 =
      SampleConcreteScene(file_doc, file_doc["seed"].get<uint64_t>(), 0, path);
  const Scene from_file = LoadScene(path);
  const Scene embedded = ParseScene(embedded_doc, "<embedded>");
  for (const Scene* s : {&from_file, &embedded}) {
    EXPECT_EQ(s->duration_s, file_doc["duration_s"].get<double>());
    EXPECT_EQ(s->seed, SampledSceneSeed(file_doc["seed"].get<uint64_t>(), 0));
    EXPECT_EQ(s->pitch.type, draw0["pitch"]["type"].get<std::string>());
    ASSERT_TRUE(s->play.has_value());
    EXPECT_EQ(s->play->pitcher.pitcher_id, draw0["play"]["pitcher"]["id"].get<int>());
    EXPECT_EQ(s->play->batter.height_m, draw0["play"]["batter"]["height_m"].get<double>());
    ASSERT_EQ(s->blocks.size(), file_doc["blocks"].size());
    for (size_t b = 0; b < s->blocks.size(); ++b) {
      const auto& jb = file_doc["blocks"][b];
      EXPECT_EQ(s->blocks[b].name, jb["name"].get<std::string>());
      EXPECT_EQ(s->blocks[b].width, jb["width_px"].get<int>());
      EXPECT_EQ(s->blocks[b].fps, jb["fps"].get<double>());
      EXPECT_EQ(s->blocks[b].shutter_s, jb["shutter_s"].get<double>());
      for (int i = 0; i < 5; ++i) EXPECT_EQ(s->blocks[b].distortion[i], jb["distortion"][i]);
      // The camera sits where the file puts it and looks at its target.
      const Eigen::Vector3d pos(jb["position_m"][0], jb["position_m"][1], jb["position_m"][2]);
      const Eigen::Vector3d at(jb["look_at_m"][0], jb["look_at_m"][1], jb["look_at_m"][2]);
      EXPECT_NEAR((s->blocks[b].CenterInWorld() - pos).norm(), 0.0, 1e-9);
      const auto px = s->blocks[b].ProjectToPixel(at);
      ASSERT_TRUE(px);
      EXPECT_NEAR(px->x(), 0.5 * (jb["width_px"].get<int>() - 1), 1e-6);
      EXPECT_NEAR(px->y(), 0.5 * (jb["height_px"].get<int>() - 1), 1e-6);
    }
    // The shipped default relies on the camera-aware defaults: no options.
    EXPECT_EQ(s->tracker_options, file_doc.value("tracker_options", nlohmann::json::object()));
  }
  EXPECT_EQ(from_file.file, path);
}

TEST(Scene, SceneWithDistributionsParsesAsItsDrawZero) {
  nlohmann::json doc = SmallScene();
  doc["seed"] = 5;
  doc["pitch"]["release_speed_mph"] = {{"uniform", {80.0, 99.0}}};
  doc["blocks"][0]["fps"] = {{"choice", {60, 120, 240}}};
  const Scene scene = ParseScene(doc, "family.json");
  const nlohmann::json draw0 = SampleConcreteScene(doc, 5, 0, "family.json");
  // The family's member 0, as `sample --seed 5` writes it, with its own seed.
  EXPECT_EQ(scene.seed, SampledSceneSeed(5, 0));
  EXPECT_EQ(scene.pitch.release_speed_mph, draw0["pitch"]["release_speed_mph"].get<double>());
  EXPECT_GE(scene.pitch.release_speed_mph, 80.0);
  EXPECT_LE(scene.pitch.release_speed_mph, 99.0);
  EXPECT_EQ(scene.blocks[0].fps, draw0["blocks"][0]["fps"].get<double>());
  // Bad nodes are reported with their path, as sample reports them.
  doc["pitch"]["spin_rpm"] = {{"normal", {2200, -1}}};
  EXPECT_THAT(ParseError(doc), HasSubstr("s.json:/pitch/spin_rpm/normal"));
}

TEST(Scene, FrameCountHandWorked) {
  nlohmann::json doc = SmallScene();
  // Frame i is exposed over [i/120, i/120 + 0.002]; it must close by 0.9 s:
  // i <= (0.9 - 0.002) * 120 = 107.76, so frames 0..107.
  EXPECT_EQ(ParseScene(doc, "s.json").FrameCount(0), 108);
  // Offset 10 ms and a 1 ms rolling shutter: the last row closes at
  // i/120 + 0.010 + 0.002 + 0.001 <= 0.9, i <= 0.887 * 120 = 106.44: 107 frames.
  doc["blocks"][0]["clock_offset_s"] = 0.010;
  doc["blocks"][0]["rolling_shutter_s"] = 0.001;
  EXPECT_EQ(ParseScene(doc, "s.json").FrameCount(0), 107);
  // 60 fps, 1/250 s shutter, 0.5 s: i/60 + 0.004 <= 0.5, i <= 29.76: 30 frames.
  doc = SmallScene();
  doc["duration_s"] = 0.5;
  doc["pitch"]["release_time_s"] = 0.1;
  doc["blocks"][0]["fps"] = 60;
  doc["blocks"][0]["shutter_s"] = 0.004;
  EXPECT_EQ(ParseScene(doc, "s.json").FrameCount(0), 30);
}

TEST(Scene, OptionalSectionsKeepDefaults) {
  const Scene s = ParseScene(SmallScene(), "s.json");
  const Weather default_weather;
  EXPECT_EQ(s.weather.temperature_c, default_weather.temperature_c);
  EXPECT_EQ(s.seed, 1u);
  EXPECT_EQ(s.blocks[0].clock_offset_s, 0.0);
  EXPECT_EQ(s.blocks[0].rolling_shutter_s, 0.0);
  EXPECT_EQ(s.pitch.type, PitchSpec().type);
  EXPECT_EQ(s.flight.stop_below_y_m, -1.0);  // documented default catch_y_m
  // hfov 30 deg on 320 px: fx = 160 / tan(15 deg).
  EXPECT_NEAR(s.blocks[0].fx, 160.0 / std::tan(15.0 * kPi / 180.0), 1e-9);
}

TEST(Scene, MissingPitchIsRejected) {
  nlohmann::json doc = SmallScene();
  doc.erase("pitch");
  const std::string msg = ParseError(doc);
  EXPECT_THAT(msg, HasSubstr("s.json:/pitch"));
  EXPECT_THAT(msg, HasSubstr("missing; expected an object"));
}

TEST(Scene, NegativeFpsIsRejected) {
  nlohmann::json doc = SmallScene();
  doc["blocks"][0]["fps"] = -120;
  const std::string msg = ParseError(doc);
  EXPECT_THAT(msg, HasSubstr("s.json:/blocks/0/fps"));
  EXPECT_THAT(msg, HasSubstr("expected a number > 0"));
}

TEST(Scene, FpsOfWrongTypeIsRejected) {
  nlohmann::json doc = SmallScene();
  doc["blocks"][0]["fps"] = "fast";
  const std::string msg = ParseError(doc);
  EXPECT_THAT(msg, HasSubstr("s.json:/blocks/0/fps"));
  EXPECT_THAT(msg, HasSubstr("expected a finite number, got string"));
}

TEST(Scene, MissingHfovWithoutKIsRejected) {
  nlohmann::json doc = SmallScene();
  doc["blocks"][0].erase("hfov_deg");
  const std::string msg = ParseError(doc);
  EXPECT_THAT(msg, HasSubstr("s.json:/blocks/0/hfov_deg"));
  EXPECT_THAT(msg, HasSubstr("missing; expected"));
  // With K instead it parses, and K is used as given.
  doc["blocks"][0]["K"] = {{400.0, 0.0, 161.0}, {0.0, 401.0, 88.5}, {0.0, 0.0, 1.0}};
  const Scene s = ParseScene(doc, "s.json");
  EXPECT_EQ(s.blocks[0].fx, 400.0);
  EXPECT_EQ(s.blocks[0].fy, 401.0);
  EXPECT_EQ(s.blocks[0].cx, 161.0);
  EXPECT_EQ(s.blocks[0].cy, 88.5);
  // Both at once is ambiguous.
  doc["blocks"][0]["hfov_deg"] = 30;
  EXPECT_THAT(ParseError(doc), HasSubstr("s.json:/blocks/0/hfov_deg: expected either K"));
}

TEST(Scene, DuplicateBlockNamesAreRejected) {
  nlohmann::json doc = SmallScene();
  doc["blocks"].push_back(doc["blocks"][0]);
  const std::string msg = ParseError(doc);
  EXPECT_THAT(msg, HasSubstr("s.json:/blocks/1/name"));
  EXPECT_THAT(msg, HasSubstr("expected a unique block name"));
}

TEST(Scene, ReleaseAfterDurationIsRejected) {
  nlohmann::json doc = SmallScene();
  doc["pitch"]["release_time_s"] = 1.2;  // duration_s is 0.9
  const std::string msg = ParseError(doc);
  EXPECT_THAT(msg, HasSubstr("s.json:/pitch/release_time_s"));
  EXPECT_THAT(msg, HasSubstr("expected"));
}

TEST(Scene, UnknownFormatIsRejected) {
  nlohmann::json doc = SmallScene();
  doc["format"] = "legotracker.scene/9";
  const std::string msg = ParseError(doc);
  EXPECT_THAT(msg, HasSubstr("s.json:/format"));
  EXPECT_THAT(msg, HasSubstr("expected \"legotracker.scene/1\""));
  EXPECT_THAT(msg, HasSubstr("legotracker.scene/9"));
}

TEST(Scene, ShutterLongerThanFrameIsRejected) {
  nlohmann::json doc = SmallScene();
  doc["blocks"][0]["shutter_s"] = 0.01;  // 1/120 s = 8.33 ms
  const std::string msg = ParseError(doc);
  EXPECT_THAT(msg, HasSubstr("s.json:/blocks/0/shutter_s"));
  EXPECT_THAT(msg, HasSubstr("expected an exposure no longer than"));
}

TEST(Scene, OddSizeNeedsLosslessVideo) {
  nlohmann::json doc = SmallScene();
  doc["blocks"][0]["width_px"] = 321;
  const std::string msg = ParseError(doc);
  EXPECT_THAT(msg, HasSubstr("s.json:/blocks/0/width_px"));
  EXPECT_THAT(msg, HasSubstr("expected an even width and height"));
  // Lossless RGB coding takes any size.
  doc["blocks"][0]["effects"] = {{"crf", 0}};
  EXPECT_EQ(ParseScene(doc, "s.json").blocks[0].width, 321);
}

TEST(Scene, NanLiteralInFileIsRejected) {
  const fs::path path =
      fs::temp_directory_path() / ("lego_scene_nan_" + std::to_string(::getpid()) + ".json");
  // Take the valid small scene and replace the block's fps by a NaN literal.
  std::string text = SmallScene().dump(2);
  const std::string fps = "\"fps\": 120";
  const size_t at = text.find(fps);
  ASSERT_NE(at, std::string::npos);
  text.replace(at, fps.size(), "\"fps\": NaN");
  {
    std::ofstream out(path);
    out << text;
  }
  const std::string msg = InputErrorText([&] { LoadScene(path.string()); });
  fs::remove(path);
  EXPECT_THAT(msg, HasSubstr(path.string() + ":"));
  EXPECT_THAT(msg, HasSubstr("\"fps\""));
  EXPECT_THAT(msg, HasSubstr("finite number"));
  // The line of the NaN: one more than the newlines in front of it.
  const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + at, '\n'));
  EXPECT_THAT(msg, HasSubstr(path.string() + ":" + std::to_string(line) + ":"));
}

TEST(Scene, BlockEffectsParseAndDefaultOff) {
  const Scene plain = ParseScene(SmallScene(), "s.json");
  ASSERT_EQ(plain.block_effects.size(), 1u);
  EXPECT_FALSE(plain.block_effects[0].camera.Any());
  EXPECT_FALSE(plain.block_effects[0].crf.has_value());
  EXPECT_TRUE(plain.block_effects[0].calibration_error.IsZero());
  EXPECT_FALSE(plain.aux_frames);
  nlohmann::json doc = SmallScene();
  doc["blocks"][0]["effects"] = nlohmann::json::parse(R"({
      "jitter": {"std_deg": [0.03, 0.02, 0.01], "correlation_time_s": 0.4},
      "noise": {"full_well_e": 5000, "read_noise_e": 3},
      "white_balance": [1.1, 1.0, 0.9], "gamma": 2.2, "exposure_gain": 0.8, "crf": 23})");
  doc["blocks"][0]["calibration_error"] =
      nlohmann::json::parse(R"({"focal_px": 5, "rotation_deg": 0.05, "translation_m": 0.02})");
  doc["render"] = {{"aux", true}};
  const Scene s = ParseScene(doc, "s.json");
  const BlockEffects& fx = s.block_effects[0];
  ASSERT_TRUE(fx.camera.jitter && fx.camera.sensor);
  EXPECT_EQ(fx.camera.jitter->std_deg, Eigen::Vector3d(0.03, 0.02, 0.01));
  EXPECT_EQ(fx.camera.jitter->correlation_time_s, 0.4);
  EXPECT_TRUE(fx.camera.sensor->noise);
  EXPECT_EQ(fx.camera.sensor->full_well_e, 5000);
  EXPECT_EQ(fx.camera.sensor->read_noise_e, 3);
  EXPECT_EQ(fx.camera.sensor->white_balance, Eigen::Vector3d(1.1, 1.0, 0.9));
  EXPECT_EQ(fx.camera.sensor->gamma, 2.2);
  EXPECT_EQ(fx.camera.sensor->exposure_gain, 0.8);
  EXPECT_EQ(fx.crf, 23);
  EXPECT_EQ(fx.calibration_error.focal_px, 5);
  EXPECT_EQ(fx.calibration_error.principal_point_px, 0);
  EXPECT_EQ(fx.calibration_error.rotation_deg, 0.05);
  EXPECT_TRUE(s.aux_frames);
  // White balance alone is a noiseless sensor model; one number is every axis.
  doc["blocks"][0]["effects"] =
      nlohmann::json::parse(R"({"white_balance": [1, 1, 0.5], "jitter": {"std_deg": 0.05}})");
  const Scene wb = ParseScene(doc, "s.json");
  EXPECT_FALSE(wb.block_effects[0].camera.sensor->noise);
  EXPECT_EQ(wb.block_effects[0].camera.jitter->std_deg, Eigen::Vector3d::Constant(0.05));
  EXPECT_EQ(wb.block_effects[0].camera.jitter->correlation_time_s,
            JitterOptions().correlation_time_s);
}

TEST(Scene, BadBlockEffectsNameTheJsonPath) {
  auto error_with = [](const char* key, const char* json) {
    nlohmann::json doc = SmallScene();
    doc["blocks"][0][key] = nlohmann::json::parse(json);
    return ParseError(doc);
  };
  EXPECT_THAT(error_with("effects", R"({"jiter": {}})"),
              HasSubstr("s.json:/blocks/0/effects/jiter"));
  EXPECT_THAT(error_with("effects", R"({"jitter": {"std_deg": -1}})"),
              HasSubstr("s.json:/blocks/0/effects/jitter/std_deg"));
  EXPECT_THAT(error_with("effects", R"({"jitter": {"correlation_time_s": 0}})"),
              HasSubstr("s.json:/blocks/0/effects/jitter/correlation_time_s"));
  EXPECT_THAT(error_with("effects", R"({"noise": {"full_well_e": 0}})"),
              HasSubstr("s.json:/blocks/0/effects/noise/full_well_e"));
  EXPECT_THAT(error_with("effects", R"({"noise": {"shot": 1}})"),
              HasSubstr("s.json:/blocks/0/effects/noise/shot"));
  EXPECT_THAT(error_with("effects", R"({"white_balance": [1, 0, 1]})"),
              HasSubstr("s.json:/blocks/0/effects/white_balance"));
  EXPECT_THAT(error_with("effects", R"({"gamma": 9})"),
              HasSubstr("s.json:/blocks/0/effects/gamma"));
  EXPECT_THAT(error_with("effects", R"({"gamma": "rec709"})"),
              HasSubstr("s.json:/blocks/0/effects/gamma"));
  EXPECT_THAT(error_with("effects", R"({"crf": 60})"), HasSubstr("s.json:/blocks/0/effects/crf"));
  EXPECT_THAT(error_with("calibration_error", R"({"focal_px": -2})"),
              HasSubstr("s.json:/blocks/0/calibration_error/focal_px"));
  EXPECT_THAT(error_with("calibration_error", R"({"K": 1})"),
              HasSubstr("s.json:/blocks/0/calibration_error/K"));
}

TEST(SceneBlock, RollTurnsTheImageAboutThePrincipalPoint) {
  // Oracle: a point imaged on the horizontal line through the principal
  // point, f pixels right of it, appears f pixels straight above it after a
  // roll of +90 degrees (the camera turns clockwise seen from behind, the
  // scene counter-clockwise in the image), and below it after -90.
  nlohmann::json doc = SmallScene();
  const Camera level = ParseScene(doc, "s.json").blocks[0];
  const Eigen::Vector3d forward =
      level.cam_from_world.Inverse().rotation * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d right = level.cam_from_world.Inverse().rotation * Eigen::Vector3d::UnitX();
  const Eigen::Vector3d point = level.CenterInWorld() + 20.0 * (forward + right);
  const Eigen::Vector2d before = *level.ProjectToPixel(point);
  ASSERT_NEAR(before.y(), level.cy, 1e-6);
  for (const double roll : {90.0, -90.0}) {
    doc["blocks"][0]["roll_deg"] = roll;
    doc["blocks"][0]["distortion"] = {0, 0, 0, 0, 0};
    const Camera rolled = ParseScene(doc, "s.json").blocks[0];
    const Eigen::Vector2d after = *rolled.ProjectToPixel(point);
    EXPECT_NEAR(after.x(), rolled.cx, 1e-6) << roll;
    EXPECT_NEAR(after.y(), rolled.cy - (roll > 0 ? 1 : -1) * rolled.fx, 1e-6) << roll;
    EXPECT_NEAR((rolled.CenterInWorld() - level.CenterInWorld()).norm(), 0.0, 1e-9);
  }
  doc["blocks"][0]["roll_deg"] = 0;
  const Camera zero = ParseScene(doc, "s.json").blocks[0];
  EXPECT_NEAR((*zero.ProjectToPixel(point) - before).norm(), 0.0, 1e-9);
}

TEST(SceneBlock, AFullCamFromWorldGivesAnyOrientation) {
  // Oracle: a camera 30 m above (0, 10, 0) looking straight down (no look-at
  // pose can say this: its image up is world up) with camera x = world x,
  // camera y = world -y, camera z = world -z, i.e. the rotation of pi about
  // x, quaternion (0, 1, 0, 0), and t = -R c. A ground point 1 m toward
  // first base images fx / 30 px right of the principal point; one 1 m toward
  // the pitcher fy / 30 px above it.
  nlohmann::json doc = SmallScene();
  auto& block = doc["blocks"][0];
  block.erase("position_m");
  block.erase("look_at_m");
  block["distortion"] = {0, 0, 0, 0, 0};
  block["cam_from_world"] = {{"rotation_wxyz", {0, 1, 0, 0}}, {"translation_m", {0, 10, 30}}};
  const Camera down = ParseScene(doc, "s.json").blocks[0];
  EXPECT_NEAR((down.CenterInWorld() - Eigen::Vector3d(0, 10, 30)).norm(), 0.0, 1e-9);
  const Eigen::Vector2d right = *down.ProjectToPixel({1, 10, 0});
  EXPECT_NEAR(right.x(), down.cx + down.fx / 30, 1e-9);
  EXPECT_NEAR(right.y(), down.cy, 1e-9);
  const Eigen::Vector2d toward_pitcher = *down.ProjectToPixel({0, 11, 0});
  EXPECT_NEAR(toward_pitcher.x(), down.cx, 1e-9);
  EXPECT_NEAR(toward_pitcher.y(), down.cy - down.fy / 30, 1e-9);

  // A pose is given one way only, and the quaternion must be a unit one.
  for (const char* key : {"position_m", "look_at_m", "roll_deg"}) {
    nlohmann::json both = doc;
    both["blocks"][0][key] =
        std::string(key) == "roll_deg" ? nlohmann::json(10) : nlohmann::json({1, 2, 3});
    try {
      ParseScene(both, "s.json");
      ADD_FAILURE() << key;
    } catch (const InputError& e) {
      EXPECT_THAT(e.what(), HasSubstr(std::string("s.json:/blocks/0/") + key));
      EXPECT_THAT(e.what(), HasSubstr("either cam_from_world"));
    }
  }
  nlohmann::json scaled = doc;
  scaled["blocks"][0]["cam_from_world"]["rotation_wxyz"] = {0, 2, 0, 0};
  try {
    ParseScene(scaled, "s.json");
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("s.json:/blocks/0/cam_from_world/rotation_wxyz"));
  }
}

TEST(SceneBlock, NamesAreSafeFileNames) {
  for (const std::string& ok :
       std::vector<std::string>{"a", "high_home", "Cam-2", std::string(64, 'x')}) {
    EXPECT_TRUE(IsSafeBlockName(ok)) << ok;
  }
  for (const std::string& bad : std::vector<std::string>{
           "", "..", ".", "a/b", "/abs", "a b", "caf\xc3\xa9", std::string(65, 'x'), "a.mp4"}) {
    EXPECT_FALSE(IsSafeBlockName(bad)) << bad;
  }
}

TEST(SceneIdentity, PlayIdIsAHashOfTheConcreteScene) {
  const nlohmann::json doc = SmallScene();
  const Scene a = ParseScene(doc, "a.json");
  EXPECT_EQ(a.play_id.size(), 16u);
  EXPECT_EQ(a.play_id, ParseScene(doc, "elsewhere.json").play_id);  // not the file name
  nlohmann::json sampled = doc;
  sampled["sampled_from"] = {{"file", "some/family.json"}, {"seed", 3}, {"index", 0}};
  EXPECT_EQ(ParseScene(sampled, "a.json").play_id, a.play_id);
  nlohmann::json other = doc;
  other["seed"] = 2;
  EXPECT_NE(ParseScene(other, "a.json").play_id, a.play_id);
  // Hand-worked: FNV-1a 64 of the empty object "{}".
  EXPECT_EQ(PlayIdOf(nlohmann::json::object()), "08f44b07b5901a25");
}

}  // namespace
}  // namespace lego
