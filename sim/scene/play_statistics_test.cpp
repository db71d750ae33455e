#include "sim/scene/play_statistics.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "sim/scene/scene.h"
#include "tests/support/scene_json.h"

namespace lego {
namespace {

using ::testing::HasSubstr;

TEST(PlayStatistics, SpreadHandWorked) {
  const Spread s = SpreadOf({4, 1, 3, 2});
  EXPECT_EQ(s.n, 4);
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_NEAR(s.sd, std::sqrt(5.0 / 3.0), 1e-12);  // sum of squares 5, n - 1 = 3
  EXPECT_EQ(s.min, 1);
  EXPECT_EQ(s.max, 4);
  EXPECT_EQ(SpreadOf({}).n, 0);
  EXPECT_EQ(SpreadOf({7}).sd, 0);
}

TEST(PlayStatistics, EventOrderViolationNamesTheFirstBrokenPair) {
  std::vector<PlayEvent> events = {{"pitcher_first_movement", 0.2},
                                   {"pitcher_leg_peak", 0.9},
                                   {"pitcher_foot_plant", 1.3},
                                   {"ball_release", 1.45},
                                   {"batter_leg_lift", 1.2},
                                   {"batter_foot_down", 1.5},
                                   {"swing_start", 1.6},
                                   {"ball_plate_crossing", 1.86}};
  EXPECT_EQ(EventOrderViolation(events, true), "");
  events[5].time_s = 1.1;  // foot down before the leg lift
  EXPECT_THAT(EventOrderViolation(events, true),
              HasSubstr("batter_leg_lift (1.2000 s) is not before batter_foot_down (1.1000 s)"));
  events[5].time_s = 1.5;
  events[2].time_s = 1.5;  // foot plant after release
  EXPECT_THAT(EventOrderViolation(events, true),
              HasSubstr("pitcher_foot_plant (1.5000 s) is not before ball_release"));
  events.erase(events.begin() + 1);  // no leg peak
  EXPECT_EQ(EventOrderViolation(events, true), "pitcher_leg_peak is missing");
  // Without people only release < plate crossing is required.
  EXPECT_EQ(EventOrderViolation({{"ball_release", 0.25}, {"ball_plate_crossing", 0.66}}, false),
            "");
  EXPECT_NE(EventOrderViolation({{"ball_release", 0.7}, {"ball_plate_crossing", 0.66}}, false), "");
}

// The REFERENCE sanity pitch: 90 mph, 2200 rpm pure backspin, released at
// y = 54 ft, z = 5.8 ft, rises about 20 in against a spinless ball; here with
// the spin axis turned by `tilt_deg` (0 = up, 90 = toward +x).
Scene SanityPitch(double spin_rpm, double tilt_deg) {
  nlohmann::json doc = {{"format", "legotracker.scene/1"},
                        {"duration_s", 1.0},
                        {"pitch",
                         {{"type", "FF"},
                          {"release_time_s", 0.1},
                          {"release_m", {0.0, 54 * 0.3048, 5.8 * 0.3048}},
                          {"release_speed_mph", 90},
                          {"spin_rpm", spin_rpm},
                          {"spin_tilt_deg", tilt_deg},
                          {"spin_efficiency", 1.0},
                          {"plate_target_m", {0.0, 0.8}}}},
                        {"blocks", nlohmann::json::array({lego::test::SmallHomeBlockJson()})}};
  return ParseScene(doc, "sanity.json");
}

PlaySummary Summary(const Scene& scene) { return SummarisePlay(scene, Play(scene)); }

TEST(PlayStatistics, BreaksOfTheSanityPitchMatchTheMagnusRise) {
  const PlaySummary none = Summary(SanityPitch(0, 0));
  const PlaySummary back = Summary(SanityPitch(2200, 0));
  const PlaySummary side = Summary(SanityPitch(2200, 90));
  EXPECT_NEAR(back.release_speed_mph, 90.0, 1e-6);
  // REFERENCE: the backspin pitch rises about 20 in against the spinless one.
  // (The spinless ball's own "induced" break is drag's vertical share.)
  EXPECT_NEAR(back.induced_vertical_break_in - none.induced_vertical_break_in, 20.0, 2.0);
  EXPECT_NEAR(back.horizontal_break_in - none.horizontal_break_in, 0.0, 0.5);
  // The axis turned toward +x: the same break, now horizontal, to a
  // right-hander's glove side (positive), and none vertically.
  EXPECT_NEAR(side.horizontal_break_in - none.horizontal_break_in, 20.0, 2.0);
  EXPECT_NEAR(side.induced_vertical_break_in - none.induced_vertical_break_in, 0.0, 0.5);
  // Released toward the plate's centre line without spin: no sideways break.
  EXPECT_NEAR(none.horizontal_break_in, 0.0, 0.3);
  // Flight release to the plate front: REFERENCE gives 0.419 s.
  ASSERT_TRUE(back.release_to_plate_s);
  EXPECT_NEAR(*back.release_to_plate_s, 0.419, 0.005);
  // PITCHf/x movement covers only 40 ft to the plate: less than the full break.
  EXPECT_GT(back.pfx_z_in, 0.3 * back.induced_vertical_break_in);
  EXPECT_LT(back.pfx_z_in, 0.7 * back.induced_vertical_break_in);
  EXPECT_EQ(back.event_order_violation, "");
}

TEST(PlayStatistics, GroupsByTypeThenPositionWithHandWorkedMeans) {
  auto play = [](const char* type, const char* position, double mph) {
    PlaySummary p;
    p.pitch_type = type;
    p.position = position;
    p.release_speed_mph = mph;
    p.first_movement_to_release_s = std::string(position) == "windup" ? 1.2 : 0.9;
    return p;
  };
  const std::vector<PlaySummary> plays = {play("SL", "windup", 84), play("FF", "stretch", 95),
                                          play("FF", "windup", 93), play("FF", "windup", 97),
                                          play("SL", "windup", 86)};
  const std::vector<PlayGroupStats> groups = GroupPlays(plays);
  ASSERT_EQ(groups.size(), 3u);
  // PitchTypeTable order: FF before SL; windup before stretch.
  EXPECT_EQ(groups[0].pitch_type, "FF");
  EXPECT_EQ(groups[0].position, "windup");
  EXPECT_EQ(groups[0].plays, 2);
  EXPECT_DOUBLE_EQ(groups[0].release_speed_mph.mean, 95.0);
  EXPECT_NEAR(groups[0].release_speed_mph.sd, std::sqrt(8.0), 1e-12);
  EXPECT_EQ(groups[1].position, "stretch");
  EXPECT_EQ(groups[1].plays, 1);
  EXPECT_EQ(groups[2].pitch_type, "SL");
  EXPECT_DOUBLE_EQ(groups[2].release_speed_mph.mean, 85.0);
  EXPECT_DOUBLE_EQ(groups[2].first_movement_to_release_s.mean, 1.2);
  const std::string table = FormatPlayStatistics(plays, groups);
  EXPECT_THAT(table, HasSubstr("event order holds in 5 of 5 plays"));
}

}  // namespace
}  // namespace lego
