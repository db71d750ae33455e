#include "tracker/track_result.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "tracker/core/input_error.h"

namespace lego {
namespace {

TrackResult OneBlockWithPlaneSpeed(bool ok, double speed_mps) {
  TrackResult r;
  r.options = nlohmann::json::object();
  BlockTrack b;
  b.name = "high_home";
  b.width = 960;
  b.height = 540;
  b.fps = 120;
  b.frame_count = 10;
  PlaneSpeedResult p;
  p.ok = ok;
  p.reason = ok ? "" : "need at least 2 per-frame speeds";
  p.release_speed_mps = speed_mps;
  p.slope_mps2 = ok ? -1.5 : std::numeric_limits<double>::quiet_NaN();
  b.plane = p;
  r.blocks.push_back(b);
  return r;
}

TEST(TrackResult, FailedPlaneSpeedWithoutASpeedReadsBack) {
  // The estimate failed: its speed is NaN, written to the file as null.
  const nlohmann::json doc = nlohmann::json::parse(
      TrackResultToJson(OneBlockWithPlaneSpeed(false, std::numeric_limits<double>::quiet_NaN()))
          .dump());
  EXPECT_TRUE(doc["blocks"][0]["plane_speed"]["release_speed_m_s"].is_null());
  const TrackResult back = TrackResultFromJson(doc, "track.json");
  ASSERT_EQ(back.blocks.size(), 1u);
  ASSERT_TRUE(back.blocks[0].plane);
  EXPECT_FALSE(back.blocks[0].plane->ok);
  EXPECT_TRUE(std::isnan(back.blocks[0].plane->release_speed_mps));
}

TEST(TrackResult, SuccessfulPlaneSpeedNeedsANumber) {
  nlohmann::json doc = TrackResultToJson(OneBlockWithPlaneSpeed(true, 40.5));
  EXPECT_DOUBLE_EQ(TrackResultFromJson(doc, "track.json").blocks[0].plane->release_speed_mps, 40.5);
  doc["blocks"][0]["plane_speed"]["release_speed_m_s"] = nullptr;
  try {
    TrackResultFromJson(doc, "track.json");
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("release_speed_m_s"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace lego
