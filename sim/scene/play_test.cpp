#include "sim/scene/play.h"

#include <gtest/gtest.h>

#include <cmath>

#include "sim/scene/scene.h"
#include "sim/truth/truth.h"
#include "tests/support/scene_json.h"

namespace lego {
namespace {

nlohmann::json PlayScene(const std::string& position, const std::string& intent, int seed) {
  nlohmann::json s = {
      {"format", "legotracker.scene/1"},
      {"seed", seed},
      {"duration_s", 2.8},
      {"play",
       {{"pitcher", {{"id", seed}, {"position", position}, {"first_movement_time_s", 0.2}}},
        {"batter", {{"id", seed + 1}, {"intent", intent}}}}},
      {"pitch", {{"type", "FF"}, {"plate_target_m", {0.0, 0.8}}}},
      {"blocks", nlohmann::json::array({lego::test::SmallHomeBlockJson()})}};
  return s;
}

TEST(Play, ReleaseComesFromTheDeliveryAndBallIsContinuousThere) {
  const Scene scene = ParseScene(PlayScene("windup", "take", 3), "play.json");
  const Play play(scene);
  ASSERT_TRUE(play.has_people());
  const double t = play.ReleaseTime();
  EXPECT_NEAR(play.EventTime("ball_release").value(), t, 1e-12);
  // In the hand just before, in flight just after: no jump in position.
  EXPECT_LT((play.BallAt(t - 1e-6) - play.BallAt(t + 1e-6)).norm(), 1e-3);
  // The flight's initial speed is the pitch's release speed.
  EXPECT_NEAR(play.pitch_flight().VelocityAt(t).norm() * 3600 / 1609.344,
              scene.pitch.release_speed_mph, 1e-6);
}

TEST(Play, EventOrderHoldsOverManyPlays) {
  int plays = 0;
  for (const char* position : {"windup", "stretch"}) {
    for (const char* intent : {"take", "swing_miss", "foul", "in_play"}) {
      for (int seed = 1; seed <= 3; ++seed) {
        const Play play(ParseScene(PlayScene(position, intent, seed), "play.json"));
        auto t = [&](const char* e) { return play.EventTime(e); };
        ASSERT_TRUE(t("pitcher_first_movement") && t("pitcher_leg_peak") &&
                    t("pitcher_foot_plant") && t("ball_release"));
        EXPECT_LT(*t("pitcher_first_movement"), *t("pitcher_leg_peak"));
        EXPECT_LT(*t("pitcher_leg_peak"), *t("pitcher_foot_plant"));
        EXPECT_LT(*t("pitcher_foot_plant"), *t("ball_release"));
        if (t("ball_plate_crossing")) {
          EXPECT_LT(*t("ball_release"), *t("ball_plate_crossing"));
        }
        const char* batter[] = {"batter_leg_lift", "batter_foot_down", "swing_start",
                                "bat_ball_contact", "batter_first_step"};
        std::optional<double> last;
        for (const char* e : batter) {
          if (!t(e)) continue;
          if (last) {
            EXPECT_LT(*last, *t(e)) << position << " " << intent << " " << e;
          }
          last = t(e);
        }
        // Contact is claimed only if bat and ball really meet: the gap between
        // the ball centre and the bat axis is within the radii there.
        if (const auto contact = t("bat_ball_contact")) {
          const BatState bat = *play.BatAt(*contact);
          const Eigen::Vector3d ball = play.BallAt(*contact);
          const Eigen::Vector3d axis = bat.tip_m - bat.knob_m;
          const double s = std::clamp((ball - bat.knob_m).dot(axis) / axis.squaredNorm(), 0.0, 1.0);
          const double dist = (ball - bat.PointAt(s)).norm();
          EXPECT_LE(dist, BallFlightOptions{}.ball_radius_m + bat.RadiusAt(s) + 1e-6);
        }
        ++plays;
      }
    }
  }
  EXPECT_EQ(plays, 24);
}

}  // namespace
}  // namespace lego
