#include "eval/scoring/player_scoring.h"

#include <gtest/gtest.h>

namespace lego {
namespace {

// A true person standing still at horizontal offset x0 (px): joints on a
// vertical line, 100 px tall, all in the image.
PersonFrameTruth Standing(const std::string& role, double x0) {
  PersonFrameTruth p;
  p.role = role;
  for (int j = 0; j < kNumCocoJoints; ++j) {
    p.joints_px[j] = {x0 + (j % 2 ? 10.0 : -10.0), 100.0 + 5.0 * j};
    p.in_image[j] = true;
  }
  return p;
}

// 10 frames with the batter at x = 200 and the catcher at x = 400; the
// tracker follows the batter in frames 0-5, the catcher in 6-7, nobody in 8,
// the batter in 9.
struct Case {
  Truth truth;
  BlockTrack track;
};

Case MakeCase() {
  Case c;
  BlockTruth block;
  block.name = "cam";
  for (int n = 0; n < 10; ++n) {
    FrameTruth f;
    f.people = {Standing("batter", 200), Standing("catcher", 400)};
    block.frames.push_back(f);
  }
  // The leg is highest in this block's image at frame 4, a frame after the
  // world-height peak.
  block.pitcher_leg_peak_image.status = ImageLegPeakTruth::Status::kScorable;
  block.pitcher_leg_peak_image.frame = 4;
  c.truth.blocks.push_back(block);
  c.truth.events = {{"batter_first_step", 0, {7}}, {"pitcher_leg_peak", 0, {3}}};

  PlayTrack play;
  PlayerTrack batter;
  batter.role = "batter";
  for (int n = 0; n < 10; ++n) {
    LocalizedFrame lf;
    lf.frame = n;
    if (n != 8) {
      const double x = (n == 6 || n == 7) ? 400 : 200;
      lf.person_index = 0;
      lf.box = {x - 10, 110, x + 10, 165};  // torso-leg box of a Standing person
      lf.miss = LocalizationMiss::kNone;
    }
    batter.localized.frames.push_back(lf);
  }
  // Joints: frame 0 only, right shoulder 3 px off, the rest exact.
  batter.joints.fps = 30;
  batter.joints.first_frame = 0;
  std::array<Eigen::Vector2d, 12> px;
  std::array<bool, 12> valid{};
  for (int j = 0; j < 12; ++j) {
    px[j] = c.truth.blocks[0].frames[0].people[0].joints_px[static_cast<int>(kBodyJoints[j])];
    valid[j] = true;
  }
  px[0] += Eigen::Vector2d(3, 0);
  batter.joints.px.push_back(px);
  batter.joints.valid.push_back(valid);
  play.batter = batter;
  BatterFirstStep step;
  step.frame = 9;
  play.batter_events.first_step = step;
  play.first_movement.frame = 2;
  c.track.name = "cam";
  c.track.fps = 30;
  c.track.players = play;
  return c;
}

TEST(PlayerScoring, LocalizationCountsRightWrongMissingAndSwaps) {
  const Case c = MakeCase();
  const PlayerModuleScores s = ScorePlayers(c.truth, 0, c.track);
  ASSERT_EQ(s.localization.size(), 1u);
  const LocalizationScore& l = s.localization[0];
  EXPECT_EQ(l.frames_with_target, 10);
  EXPECT_EQ(l.frames_right, 7);  // 0-5 and 9
  EXPECT_EQ(l.frames_wrong, 2);  // 6, 7
  EXPECT_EQ(l.frames_missing, 1);
  EXPECT_EQ(l.swaps, 2);  // right -> wrong at 6, wrong -> right at 9
  EXPECT_DOUBLE_EQ(l.ShareRight(), 0.7);
  // 12 joints, one 3 px off.
  EXPECT_EQ(l.joint_samples, 12);
  EXPECT_NEAR(l.mean_joint_error_px, 3.0 / 12, 1e-12);
}

TEST(PlayerScoring, EventErrorsAreEstimateMinusTruth) {
  const Case c = MakeCase();
  const PlayerModuleScores s = ScorePlayers(c.truth, 0, c.track);
  ASSERT_TRUE(s.batter_first_step_error);
  EXPECT_EQ(*s.batter_first_step_error, 2);  // 9 - 7
  ASSERT_TRUE(s.first_movement_error);
  EXPECT_EQ(*s.first_movement_error, -2);  // 2 - 4 (image leg peak)
  ASSERT_TRUE(s.first_movement_world_error);
  EXPECT_EQ(*s.first_movement_world_error, -1);  // 2 - 3 (world leg peak)
  EXPECT_FALSE(s.batter_leg_lift_error);         // not estimated
  EXPECT_FALSE(s.release_from_arm_error);        // no truth event either
}

TEST(PlayerScoring, FramesWithTheTargetOutOfViewAreCountedApart) {
  Case c = MakeCase();
  // Frame 2: the batter has only 8 of 18 joints in the image (the tracker
  // still reports him); frame 8: none (the tracker reports nobody).
  for (int j = 0; j < kNumCocoJoints; ++j) {
    c.truth.blocks[0].frames[2].people[0].in_image[j] = j < 8;
    c.truth.blocks[0].frames[8].people[0].in_image[j] = false;
  }
  const LocalizationScore l = ScorePlayers(c.truth, 0, c.track).localization[0];
  EXPECT_EQ(l.frames_out_of_view, 2);
  EXPECT_EQ(l.frames_out_of_view_found, 1);  // frame 2
  EXPECT_EQ(l.frames_with_target, 8);
  EXPECT_EQ(l.frames_right, 6);    // 0, 1, 3-5, 9
  EXPECT_EQ(l.frames_wrong, 2);    // 6, 7
  EXPECT_EQ(l.frames_missing, 0);  // frame 8 is out of view
  EXPECT_DOUBLE_EQ(l.ShareRight(), 0.75);
}

TEST(PlayerScoring, EventsListEstimateAndTruthEvenWhenOneIsMissing) {
  const Case c = MakeCase();
  const PlayerModuleScores s = ScorePlayers(c.truth, 0, c.track);
  auto find = [&](const std::string& name) -> const EventComparison* {
    for (const EventComparison& e : s.events) {
      if (e.name == name) return &e;
    }
    return nullptr;
  };
  const EventComparison* step = find("batter_first_step");
  ASSERT_NE(step, nullptr);
  EXPECT_EQ(step->estimate_frame, std::optional<int>(9));
  EXPECT_EQ(step->truth_frame, std::optional<int>(7));
  const EventComparison* lift = find("batter_leg_lift");
  ASSERT_NE(lift, nullptr);
  EXPECT_FALSE(lift->estimate_frame);
  EXPECT_FALSE(lift->truth_frame);
  const nlohmann::json j = s.ToJson();
  EXPECT_EQ(j["events"]["batter_first_step"]["error_frames"], 2);
  EXPECT_TRUE(j["events"]["batter_leg_lift"]["truth_frame"].is_null());
}

TEST(PlayerScoring, FirstMovementIsNotScorableWhenTheLegsAreOutOfViewAtTheImagePeak) {
  Case c = MakeCase();
  c.truth.blocks[0].pitcher_leg_peak_image.status = ImageLegPeakTruth::Status::kLegsOutOfView;
  const PlayerModuleScores s = ScorePlayers(c.truth, 0, c.track);
  // Neither a hit nor a miss: no error, the reason given.
  EXPECT_FALSE(s.first_movement_error);
  const nlohmann::json j = s.ToJson();
  EXPECT_EQ(j["events"]["first_movement"]["scorable"], false);
  EXPECT_EQ(j["events"]["first_movement"]["not_scorable_reason"], "legs_out_of_view");
  EXPECT_TRUE(j["events"]["first_movement"]["error_frames"].is_null());
  EXPECT_TRUE(j["first_movement_error_frames"].is_null());
  // The world peak is still compared.
  ASSERT_TRUE(s.first_movement_world_error);
  EXPECT_EQ(*s.first_movement_world_error, -1);
  EXPECT_EQ(j["events"]["first_movement_world"]["scorable"], true);
}

}  // namespace
}  // namespace lego
