#include "tracker/pipeline/track_result.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "tracker/ball/plane_speed.h"
#include "tracker/core/camera.h"
#include "tracker/core/input_error.h"

namespace lego {
namespace {

// A camera 10 m to the side of the mound-plate line, looking at it.
Camera SideCamera() {
  Camera c = Camera::LookAt("side", {10, 9, 1.5}, {0, 9, 1.5}, 320, 180, 60);
  c.fps = 100;
  return c;
}

// Through the text of a file, as `track` writes it and `score` reads it
// (non-finite numbers become null there).
TrackResult ThroughFile(const TrackResult& result, const std::string& file) {
  return TrackResultFromJson(nlohmann::json::parse(TrackResultToJson(result).dump()), file);
}

TrackResult OneBlockWithPlane(const PlaneSpeedResult& plane) {
  TrackResult result;
  result.options = nlohmann::json::object();
  BlockTrack b;
  b.name = "side";
  b.video = "side.mp4";
  b.width = 320;
  b.height = 180;
  b.fps = 100;
  b.frame_count = 10;
  b.has_camera = true;
  b.plane = plane;
  result.blocks.push_back(b);
  return result;
}

// A failed plane estimate has no speed (NaN, written as null): track.json
// must still read back, as `score` reads what `track` wrote.
TEST(TrackResult, FailedPlaneSpeedRoundTrips) {
  const Camera cam = SideCamera();
  // Two observations 1 ms apart and 20 px apart: ~12 m in 1 ms, far above
  // any pitch speed, so no per-frame speed is kept.
  const std::vector<TimedPixel> track = {{0.100, {100, 90}}, {0.101, {300, 90}}};
  const PlaneSpeedResult failed = EstimatePlaneSpeed(track, cam, std::nullopt, PlaneSpeedOptions{});
  ASSERT_FALSE(failed.ok);
  ASSERT_TRUE(std::isnan(failed.release_speed_mps));
  const TrackResult back = ThroughFile(OneBlockWithPlane(failed), "track.json");
  ASSERT_EQ(back.blocks.size(), 1u);
  ASSERT_TRUE(back.blocks[0].plane.has_value());
  EXPECT_FALSE(back.blocks[0].plane->ok);
  EXPECT_TRUE(std::isnan(back.blocks[0].plane->release_speed_mps));
  EXPECT_EQ(back.blocks[0].plane->reason, failed.reason);
  EXPECT_FALSE(failed.reason.empty());
  EXPECT_DOUBLE_EQ(back.blocks[0].plane->release_time_s, 0.100);

  // No observation at all: no release time either.
  const PlaneSpeedResult empty = EstimatePlaneSpeed({}, cam, std::nullopt, PlaneSpeedOptions{});
  const TrackResult back_empty = ThroughFile(OneBlockWithPlane(empty), "track.json");
  EXPECT_TRUE(std::isnan(back_empty.blocks[0].plane->release_time_s));
}

TEST(TrackResult, SuccessfulPlaneSpeedRoundTrips) {
  PlaneSpeedResult ok;
  ok.ok = true;
  ok.release_speed_mps = 40.25;
  ok.release_time_s = 1.5;
  const TrackResult back = ThroughFile(OneBlockWithPlane(ok), "t.json");
  ASSERT_TRUE(back.blocks[0].plane->ok);
  EXPECT_DOUBLE_EQ(back.blocks[0].plane->release_speed_mps, 40.25);
  EXPECT_DOUBLE_EQ(back.blocks[0].plane->release_time_s, 1.5);
}

// An estimate that says it succeeded must carry a speed.
TEST(TrackResult, SuccessfulPlaneSpeedNeedsANumber) {
  PlaneSpeedResult ok;
  ok.ok = true;
  ok.release_speed_mps = 40.5;
  nlohmann::json doc = TrackResultToJson(OneBlockWithPlane(ok));
  doc["blocks"][0]["plane_speed"]["release_speed_m_s"] = nullptr;
  try {
    TrackResultFromJson(doc, "track.json");
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("release_speed_m_s"), std::string::npos) << e.what();
  }
}

// The batter's run view (a calibrated block's) reads back, and a block
// without one writes null and reads back without.
TEST(TrackResult, BatterRunViewRoundTrips) {
  TrackResult result = OneBlockWithPlane(PlaneSpeedResult{});
  PlayTrack play;
  BatterRunView view;
  view.stance_m = {0.9, 0.2, 0};
  view.direction = {0.6, 0.8};
  view.px_per_m_along_run = 27.5;
  view.px_per_m_upright = 46.25;
  play.batter_run_view = view;
  result.blocks[0].players = play;
  const TrackResult back = ThroughFile(result, "t.json");
  ASSERT_TRUE(back.blocks[0].players && back.blocks[0].players->batter_run_view);
  const BatterRunView& r = *back.blocks[0].players->batter_run_view;
  EXPECT_EQ(r.stance_m, view.stance_m);
  EXPECT_EQ(r.direction, view.direction);
  EXPECT_EQ(r.px_per_m_along_run, 27.5);
  EXPECT_EQ(r.px_per_m_upright, 46.25);

  result.blocks[0].players->batter_run_view.reset();
  const nlohmann::json j = TrackResultToJson(result);
  EXPECT_TRUE(j["blocks"][0]["play"]["batter_run_view"].is_null());
  EXPECT_FALSE(ThroughFile(result, "t.json").blocks[0].players->batter_run_view);
}

// A failed multi-block fit has no release time or speed (NaN, written as
// null): `score` must still read what `track` wrote.
TEST(TrackResult, FailedMultiBlockFitRoundTrips) {
  TrackResult result = OneBlockWithPlane(PlaneSpeedResult{});
  MultiBlockTrack m;
  m.ok = false;
  m.reason = "the fitted trajectory never reaches y0";
  m.observations = 26;
  m.release_time_s = std::numeric_limits<double>::quiet_NaN();
  m.release_speed_m_s = std::numeric_limits<double>::quiet_NaN();
  result.multi_block = m;
  const nlohmann::json text = nlohmann::json::parse(TrackResultToJson(result).dump());
  EXPECT_TRUE(text["multi_block"]["release_time_s"].is_null());
  const TrackResult back = ThroughFile(result, "t.json");
  ASSERT_TRUE(back.multi_block);
  EXPECT_FALSE(back.multi_block->ok);
  EXPECT_EQ(back.multi_block->reason, m.reason);
  EXPECT_EQ(back.multi_block->observations, 26);
  EXPECT_TRUE(std::isnan(back.multi_block->release_time_s));
  EXPECT_TRUE(std::isnan(back.multi_block->release_speed_m_s));
}

}  // namespace
}  // namespace lego
