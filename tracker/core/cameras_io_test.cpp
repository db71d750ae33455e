#include "tracker/core/cameras_io.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <functional>
#include <string>

#include "tests/support/test_util.h"
#include "tracker/core/input_error.h"
#include "tracker/core/json_reader.h"
#include "tracker/core/random_streams.h"

namespace lego {
namespace {

using ::lego::testing::InputErrorText;

using ::testing::HasSubstr;

std::vector<Camera> TestCameras() {
  Camera a = Camera::LookAt("high_home", {0.6, -22.0, 13.0}, {0.0, 5.0, 1.2}, 960, 540, 27.0);
  a.distortion = {-0.05, 0.01, 0.0007, -0.0003, 0.002};
  a.fps = 120;
  a.shutter_s = 0.002;
  a.clock_offset_s = 0.0;
  a.rolling_shutter_s = 0.0;
  Camera b = Camera::LookAt("high_first", {22.0, 8.5, 9.5}, {0.0, 8.2, 1.0}, 1280, 720, 40.0);
  b.fx = 1750.25;  // fx != fy and an off-centre principal point
  b.fy = 1748.5;
  b.cx = 641.3;
  b.cy = 355.9;
  b.distortion = {-0.08, 0.02, 0.0, 0.0, -0.001};
  b.fps = 59.94;
  b.shutter_s = 1.0 / 500;
  b.clock_offset_s = -0.0123;
  b.rolling_shutter_s = 0.0151;
  return {a, b};
}

TEST(CamerasIo, RoundTripEqualsInput) {
  const std::vector<Camera> in = TestCameras();
  // Through text, as a file would carry it.
  const nlohmann::json doc = nlohmann::json::parse(CamerasToJson(in).dump(1));
  EXPECT_EQ(doc.at("format"), "legotracker.cameras/1");
  const std::vector<Camera> out = CamerasFromJson(doc, "cameras.json");
  ASSERT_EQ(out.size(), in.size());
  pcg32 rng(12345, 1);
  for (size_t c = 0; c < in.size(); ++c) {
    SCOPED_TRACE(in[c].name);
    EXPECT_EQ(out[c].name, in[c].name);
    EXPECT_EQ(out[c].width, in[c].width);
    EXPECT_EQ(out[c].height, in[c].height);
    EXPECT_EQ(out[c].fx, in[c].fx);
    EXPECT_EQ(out[c].fy, in[c].fy);
    EXPECT_EQ(out[c].cx, in[c].cx);
    EXPECT_EQ(out[c].cy, in[c].cy);
    EXPECT_EQ(out[c].distortion, in[c].distortion);
    EXPECT_EQ(out[c].fps, in[c].fps);
    EXPECT_EQ(out[c].shutter_s, in[c].shutter_s);
    EXPECT_EQ(out[c].clock_offset_s, in[c].clock_offset_s);
    EXPECT_EQ(out[c].rolling_shutter_s, in[c].rolling_shutter_s);
    // The quaternion is re-normalized on read: equal to rounding.
    EXPECT_LT(
        (out[c].cam_from_world.rotation.coeffs() - in[c].cam_from_world.rotation.coeffs()).norm(),
        1e-15);
    EXPECT_EQ(out[c].cam_from_world.translation, in[c].cam_from_world.translation);
    for (int i = 0; i < 5; ++i) {
      const double x = UniformRange(rng, -2.0, 2.0);
      const double y = UniformRange(rng, 0.0, 18.0);
      const double z = UniformRange(rng, 0.2, 3.0);
      const Eigen::Vector3d p(x, y, z);
      const auto a = in[c].ProjectToPixel(p);
      const auto b = out[c].ProjectToPixel(p);
      ASSERT_TRUE(a && b);
      EXPECT_NEAR((*a - *b).norm(), 0.0, 1e-12) << p.transpose();
    }
    // Timing: same exposure times for any frame.
    EXPECT_EQ(out[c].FrameOpenTime(37), in[c].FrameOpenTime(37));
  }
}

TEST(CamerasIo, ReadCamerasFileRoundTrip) {
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("lego_cameras_" + std::to_string(::getpid()) + ".json"))
                               .string();
  const std::vector<Camera> in = TestCameras();
  WriteJsonFileAtomic(path, CamerasToJson(in));
  const std::vector<Camera> out = ReadCamerasFile(path);
  std::filesystem::remove(path);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[1].name, "high_first");
  EXPECT_EQ(out[1].rolling_shutter_s, 0.0151);
  const Eigen::Vector3d p(0.1, 10.0, 1.5);
  EXPECT_NEAR((*out[1].ProjectToPixel(p) - *in[1].ProjectToPixel(p)).norm(), 0.0, 1e-12);
}

TEST(CamerasIo, OptionalTimingKeysDefaultToZero) {
  nlohmann::json doc = CamerasToJson(TestCameras());
  doc["blocks"][1].erase("clock_offset_s");
  doc["blocks"][1].erase("rolling_shutter_s");
  const auto out = CamerasFromJson(doc, "c.json");
  EXPECT_EQ(out[1].clock_offset_s, 0.0);
  EXPECT_EQ(out[1].rolling_shutter_s, 0.0);
}

TEST(CamerasIo, AnUnknownClockIsWrittenOnlyWhenUnknownAndReadBothWays) {
  std::vector<Camera> cams = TestCameras();
  nlohmann::json doc = CamerasToJson(cams);
  EXPECT_FALSE(doc["blocks"][1].contains("clock_offset_known"));  // files as before
  cams[1].clock_offset_known = false;
  doc = CamerasToJson(cams);
  EXPECT_EQ(doc["blocks"][1]["clock_offset_known"], false);
  std::vector<Camera> back = CamerasFromJson(doc, "c.json");
  EXPECT_TRUE(back[0].clock_offset_known);
  EXPECT_FALSE(back[1].clock_offset_known);
  EXPECT_EQ(back[1].clock_offset_s, -0.0123);  // kept as the starting value
  // A null offset says the same.
  doc["blocks"][1].erase("clock_offset_known");
  doc["blocks"][1]["clock_offset_s"] = nullptr;
  back = CamerasFromJson(doc, "c.json");
  EXPECT_FALSE(back[1].clock_offset_known);
  EXPECT_EQ(back[1].clock_offset_s, 0.0);
  doc["blocks"][1]["clock_offset_known"] = "no";
  EXPECT_THAT(InputErrorText([&] { CamerasFromJson(doc, "c.json"); }),
              HasSubstr("clock_offset_known"));
}

TEST(CamerasIo, DuplicateBlockNameIsRejected) {
  nlohmann::json doc = CamerasToJson(TestCameras());
  doc["blocks"][1]["name"] = "high_home";
  const std::string msg = InputErrorText([&] { CamerasFromJson(doc, "c.json"); });
  EXPECT_THAT(msg, HasSubstr("c.json:/blocks/1/name"));
  EXPECT_THAT(msg, HasSubstr("expected a unique block name"));
  EXPECT_THAT(msg, HasSubstr("high_home"));
}

TEST(CamerasIo, NonUnitQuaternionIsRejected) {
  nlohmann::json doc = CamerasToJson(TestCameras());
  doc["blocks"][0]["cam_from_world"]["rotation_wxyz"] = {1.0, 0.1, 0.0, 0.0};  // norm 1.005
  const std::string msg = InputErrorText([&] { CamerasFromJson(doc, "c.json"); });
  EXPECT_THAT(msg, HasSubstr("c.json:/blocks/0/cam_from_world/rotation_wxyz"));
  EXPECT_THAT(msg, HasSubstr("expected a unit quaternion"));
}

TEST(CamerasIo, ShutterLongerThanFrameIntervalIsRejected) {
  nlohmann::json doc = CamerasToJson(TestCameras());
  // 1/59.94 s = 16.68 ms < 17 ms.
  doc["blocks"][1]["shutter_s"] = 0.017;
  const std::string msg = InputErrorText([&] { CamerasFromJson(doc, "c.json"); });
  EXPECT_THAT(msg, HasSubstr("c.json:/blocks/1/shutter_s"));
  EXPECT_THAT(msg, HasSubstr("expected an exposure no longer than the frame interval"));
  // Exactly 1/fps is allowed.
  doc["blocks"][1]["shutter_s"] = 1.0 / 59.94;
  EXPECT_NO_THROW(CamerasFromJson(doc, "c.json"));
}

TEST(CamerasIo, MissingKIsRejected) {
  nlohmann::json doc = CamerasToJson(TestCameras());
  doc["blocks"][0].erase("K");
  const std::string msg = InputErrorText([&] { CamerasFromJson(doc, "c.json"); });
  EXPECT_THAT(msg, HasSubstr("c.json:/blocks/0/K"));
  EXPECT_THAT(msg, HasSubstr("missing"));
  EXPECT_THAT(msg, HasSubstr("expected"));
}

TEST(CamerasIo, OtherBadInputsNameTheirPath) {
  {
    nlohmann::json doc = CamerasToJson(TestCameras());
    doc["format"] = "legotracker.cameras/2";
    EXPECT_THAT(InputErrorText([&] { CamerasFromJson(doc, "c.json"); }),
                HasSubstr("c.json:/format"));
  }
  {
    nlohmann::json doc = CamerasToJson(TestCameras());
    doc["blocks"] = nlohmann::json::array();
    EXPECT_THAT(InputErrorText([&] { CamerasFromJson(doc, "c.json"); }),
                HasSubstr("c.json:/blocks: expected at least one block"));
  }
  {
    nlohmann::json doc = CamerasToJson(TestCameras());
    doc["blocks"][1]["K"][1][1] = -5.0;
    EXPECT_THAT(InputErrorText([&] { CamerasFromJson(doc, "c.json"); }),
                HasSubstr("c.json:/blocks/1/K: expected focal lengths"));
  }
  {
    nlohmann::json doc = CamerasToJson(TestCameras());
    doc["blocks"][0]["distortion"] = {0.1, 0.0, 0.0, 0.0};
    EXPECT_THAT(InputErrorText([&] { CamerasFromJson(doc, "c.json"); }),
                HasSubstr("c.json:/blocks/0/distortion"));
  }
  {
    nlohmann::json doc = CamerasToJson(TestCameras());
    doc["blocks"][0]["rolling_shutter_s"] = -0.001;
    EXPECT_THAT(InputErrorText([&] { CamerasFromJson(doc, "c.json"); }),
                HasSubstr("c.json:/blocks/0/rolling_shutter_s"));
  }
}

}  // namespace
}  // namespace lego
