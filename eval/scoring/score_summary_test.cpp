#include "eval/scoring/score_summary.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "tracker/core/input_error.h"

namespace lego {
namespace {

using nlohmann::json;

json Event(std::optional<int> estimate, std::optional<int> truth) {
  auto v = [](std::optional<int> x) { return x ? json(*x) : json(nullptr); };
  return {{"estimate_frame", v(estimate)}, {"truth_frame", v(truth)}};
}

json Localization(const char* role, int with_target, int right, int wrong, int missing,
                  int out_of_view, int out_found, int swaps, double joint_error) {
  return {{"role", role},
          {"frames_with_target", with_target},
          {"frames_right", right},
          {"frames_wrong", wrong},
          {"frames_missing", missing},
          {"frames_out_of_view", out_of_view},
          {"frames_out_of_view_found", out_found},
          {"swaps", swaps},
          {"mean_joint_error_px", joint_error}};
}

json Block(const char* name, int tp, int positives, int detections, json release_estimate,
           int release_truth, json single_error, json plane_error) {
  return {{"name", name},
          {"ball", {{"true_positives", tp}, {"positives", positives}, {"detections", detections}}},
          {"release_frame_estimate", release_estimate},
          {"release_frame_truth", release_truth},
          {"single_camera_release_frame_error", single_error},
          {"plane_release_speed_error_mph", plane_error}};
}

json Doc(json blocks, json multi_release) {
  return {{"format", "legotracker.scores/1"},
          {"blocks", blocks},
          {"multi_block", {{"release_speed_error_mph", multi_release}}}};
}

// Three plays. A and B have the current per-event records; C is an older
// file with only *_error_frames, and a second block without players.
std::vector<json> ThreePlays() {
  json a = Block("cam", 8, 10, 9, 101, 100, -1, 2.0);
  a["players"] = {{"events",
                   {{"first_movement", Event(52, 50)},
                    {"batter_first_step", Event(210, 200)},
                    {"batter_leg_lift", Event(99, 100)}}},
                  {"bat", {{"swing_frames", 10}, {"tip_and_base_within", 8}}},
                  {"glove", {{"frames", 25}, {"within", 20}}},
                  {"localization", {Localization("pitcher", 100, 90, 2, 8, 5, 1, 1, 1.0)}}};
  json b = Block("cam", 5, 10, 5, 97, 100, -2, -4.0);
  b["players"] = {{"events",
                   {{"first_movement", Event(47, 50)},
                    {"batter_first_step", Event(150, std::nullopt)},
                    {"batter_leg_lift", Event(std::nullopt, 120)}}},
                  {"bat", {{"swing_frames", 10}, {"tip_and_base_within", 2}}},
                  {"glove", {{"frames", 5}, {"within", 5}}},
                  {"localization", {Localization("pitcher", 50, 50, 0, 0, 0, 0, 0, 2.0)}}};
  json c = Block("cam", 7, 10, 10, nullptr, 120, nullptr, nullptr);
  c["players"] = {{"first_movement_error_frames", 0},
                  {"batter_first_step_error_frames", nullptr},
                  {"bat", {{"swing_frames", 5}, {"tip_and_base_within", 5}}},
                  {"glove", {{"frames", 0}, {"within", 0}}},
                  {"localization", json::array()}};
  json other = Block("side", 1, 2, 1, 100, 100, 0, nullptr);
  return {Doc({a}, 1.0), Doc({b}, nullptr), Doc({c, other}, -3.0)};
}

const EventSummary* FindEvent(const BlockSummary& b, const std::string& name) {
  for (const EventSummary& e : b.events) {
    if (e.name == name) return &e;
  }
  return nullptr;
}
const CountSummary* FindCount(const BlockSummary& b, const std::string& name) {
  for (const CountSummary& c : b.counts) {
    if (c.name == name) return &c;
  }
  return nullptr;
}
const ValueSummary* FindValue(const BlockSummary& b, const std::string& name) {
  for (const ValueSummary& v : b.values) {
    if (v.name == name) return &v;
  }
  return nullptr;
}

TEST(ScoreSummary, EventsCountWithinToleranceMissedAndFalse) {
  const ScoreSummary s = SummarizeScores(ThreePlays(), {"a", "b", "c"}, DefaultEventTolerances());
  ASSERT_EQ(s.blocks.size(), 2u);
  const BlockSummary& cam = s.blocks[0];
  EXPECT_EQ(cam.name, "cam");
  EXPECT_EQ(cam.plays, 3);
  EXPECT_EQ(cam.plays_with_players, 3);

  // Release frame (+-1): +1 in, -3 out, C missed.
  const EventSummary* release = FindEvent(cam, "release_frame");
  ASSERT_NE(release, nullptr);
  EXPECT_EQ(release->plays_with_truth, 3);
  EXPECT_EQ(release->estimated, 2);
  EXPECT_EQ(release->within, 1);
  EXPECT_DOUBLE_EQ(release->ShareWithin(), 1.0 / 3);
  EXPECT_DOUBLE_EQ(release->mean_error_frames, -1.0);     // (1 - 3) / 2
  EXPECT_DOUBLE_EQ(release->mean_abs_error_frames, 2.0);  // (1 + 3) / 2

  // First movement (+-2): +2 in, -3 out, C's legacy 0 in.
  const EventSummary* fm = FindEvent(cam, "first_movement");
  ASSERT_NE(fm, nullptr);
  EXPECT_EQ(fm->tolerance_frames, 2);
  EXPECT_EQ(fm->plays_with_truth, 3);
  EXPECT_EQ(fm->within, 2);
  EXPECT_DOUBLE_EQ(fm->mean_error_frames, -1.0 / 3);
  EXPECT_DOUBLE_EQ(fm->mean_abs_error_frames, 5.0 / 3);

  // First step (+-3): +10 out; B's estimate without a run is a false one.
  const EventSummary* step = FindEvent(cam, "batter_first_step");
  ASSERT_NE(step, nullptr);
  EXPECT_EQ(step->plays_with_truth, 1);
  EXPECT_EQ(step->within, 0);
  EXPECT_EQ(step->false_estimates, 1);
  EXPECT_DOUBLE_EQ(step->mean_error_frames, 10.0);

  // Leg lift: -1 in, B missed: one of two.
  const EventSummary* lift = FindEvent(cam, "batter_leg_lift");
  ASSERT_NE(lift, nullptr);
  EXPECT_EQ(lift->plays_with_truth, 2);
  EXPECT_EQ(lift->estimated, 1);
  EXPECT_DOUBLE_EQ(lift->ShareWithin(), 0.5);

  // Single-camera release error: -1 in, -2 out, C null with a true release.
  const EventSummary* single = FindEvent(cam, "single_camera_release_frame");
  ASSERT_NE(single, nullptr);
  EXPECT_EQ(single->plays_with_truth, 3);
  EXPECT_EQ(single->within, 1);
  EXPECT_DOUBLE_EQ(single->mean_error_frames, -1.5);
}

TEST(ScoreSummary, SharesArePooledAndValuesAveraged) {
  const ScoreSummary s = SummarizeScores(ThreePlays(), {"a", "b", "c"}, DefaultEventTolerances());
  const BlockSummary& cam = s.blocks[0];
  const CountSummary* bat = FindCount(cam, "bat_tip_and_base_within_10px");
  ASSERT_NE(bat, nullptr);
  EXPECT_EQ(bat->count, 15);
  EXPECT_EQ(bat->total, 25);
  EXPECT_DOUBLE_EQ(bat->Share(), 0.6);
  const CountSummary* ball = FindCount(cam, "ball_true_positives_per_positive");
  ASSERT_NE(ball, nullptr);
  EXPECT_DOUBLE_EQ(ball->Share(), 20.0 / 30);
  const CountSummary* precision = FindCount(cam, "ball_true_positives_per_detection");
  ASSERT_NE(precision, nullptr);
  EXPECT_DOUBLE_EQ(precision->Share(), 20.0 / 24);
  const CountSummary* glove = FindCount(cam, "glove_within_10px");
  ASSERT_NE(glove, nullptr);
  EXPECT_DOUBLE_EQ(glove->Share(), 25.0 / 30);
  const CountSummary* right = FindCount(cam, "pitcher_right_person");
  ASSERT_NE(right, nullptr);
  EXPECT_EQ(right->count, 140);
  EXPECT_EQ(right->total, 150);
  const CountSummary* oov = FindCount(cam, "pitcher_found_while_out_of_view");
  ASSERT_NE(oov, nullptr);
  EXPECT_EQ(oov->count, 1);
  EXPECT_EQ(oov->total, 5);

  const ValueSummary* plane = FindValue(cam, "plane_release_speed_error_mph");
  ASSERT_NE(plane, nullptr);
  EXPECT_EQ(plane->plays, 2);
  EXPECT_DOUBLE_EQ(plane->mean, -1.0);
  EXPECT_DOUBLE_EQ(plane->mean_abs, 3.0);
  EXPECT_DOUBLE_EQ(plane->rms, std::sqrt(10.0));
  const ValueSummary* joint = FindValue(cam, "pitcher_mean_joint_error_px");
  ASSERT_NE(joint, nullptr);
  EXPECT_DOUBLE_EQ(joint->mean, 1.5);

  // The second block only in C, no players: ball and release only.
  const BlockSummary& side = s.blocks[1];
  EXPECT_EQ(side.name, "side");
  EXPECT_EQ(side.plays, 1);
  EXPECT_EQ(side.plays_with_players, 0);
  EXPECT_EQ(FindCount(side, "bat_tip_and_base_within_10px"), nullptr);
  EXPECT_EQ(FindEvent(side, "batter_first_step"), nullptr);
  ASSERT_NE(FindEvent(side, "release_frame"), nullptr);
  EXPECT_EQ(FindEvent(side, "release_frame")->within, 1);

  EXPECT_EQ(s.multi_release_speed_error_mph.plays, 2);
  EXPECT_DOUBLE_EQ(s.multi_release_speed_error_mph.mean, -1.0);
  EXPECT_DOUBLE_EQ(s.multi_release_speed_error_mph.mean_abs, 2.0);

  // The JSON carries the same numbers.
  const json j = s.ToJson();
  EXPECT_EQ(j["format"], "legotracker.score_summary/1");
  EXPECT_EQ(j["blocks"][0]["events"]["first_movement"]["within"], 2);
  EXPECT_EQ(j["blocks"][0]["counts"]["bat_tip_and_base_within_10px"]["count"], 15);
  EXPECT_DOUBLE_EQ(j["blocks"][0]["values"]["plane_release_speed_error_mph"]["rms"].get<double>(),
                   std::sqrt(10.0));
}

TEST(ScoreSummary, NotScorablePlaysAreNeitherHitsNorMisses) {
  std::vector<json> docs = ThreePlays();
  // A's first movement (+2, within) and B's (-3, outside) become not
  // scorable; B's even without an estimate it would not be a miss.
  json& a = docs[0]["blocks"][0]["players"]["events"]["first_movement"];
  a["scorable"] = false;
  a["not_scorable_reason"] = "legs_out_of_view";
  json& b = docs[1]["blocks"][0]["players"]["events"]["first_movement"];
  b = Event(std::nullopt, 50);
  b["scorable"] = false;
  const ScoreSummary s = SummarizeScores(docs, {"a", "b", "c"}, DefaultEventTolerances());
  const EventSummary* fm = FindEvent(s.blocks[0], "first_movement");
  ASSERT_NE(fm, nullptr);
  EXPECT_EQ(fm->not_scorable, 2);
  EXPECT_EQ(fm->plays_with_truth, 1);  // C's legacy 0
  EXPECT_EQ(fm->within, 1);
  EXPECT_EQ(fm->false_estimates, 0);
  EXPECT_EQ(s.ToJson()["blocks"][0]["events"]["first_movement"]["not_scorable"], 2);
  docs[0]["blocks"][0]["players"]["events"]["first_movement"]["scorable"] = "no";
  EXPECT_THROW(SummarizeScores(docs, {"a", "b", "c"}, DefaultEventTolerances()), InputError);
}

TEST(ScoreSummary, ToleranceOverrideChangesWhatIsWithin) {
  std::map<std::string, EventTolerance> tol = DefaultEventTolerances();
  tol["batter_first_step"].frames = 10;
  tol["release_frame"].frames = 3;
  const ScoreSummary s = SummarizeScores(ThreePlays(), {"a", "b", "c"}, tol);
  EXPECT_EQ(FindEvent(s.blocks[0], "batter_first_step")->within, 1);
  EXPECT_EQ(FindEvent(s.blocks[0], "release_frame")->within, 2);
}

// A block "b30" at 30 fps with first-movement errors +2 and -3 frames and a
// block "b120" at 120 fps with +8 and -9. At 0.067 s the tolerance is 2.01
// frames at 30 fps and 8.04 at 120 fps: +2 and +8 are within, -3 and -9 not.
TEST(ScoreSummary, ToleranceInSecondsUsesEachBlocksFrameRate) {
  auto play = [](int error30, int error120) {
    json b30 = Block("b30", 1, 1, 1, 100, 100, 0, nullptr);
    b30["fps"] = 30;
    b30["players"] = {{"events", {{"first_movement", Event(50 + error30, 50)}}},
                      {"bat", {{"swing_frames", 0}, {"tip_and_base_within", 0}}},
                      {"glove", {{"frames", 0}, {"within", 0}}},
                      {"localization", json::array()}};
    json b120 = b30;
    b120["name"] = "b120";
    b120["fps"] = 120;
    b120["players"]["events"]["first_movement"] = Event(200 + error120, 200);
    return Doc({b30, b120}, nullptr);
  };
  const std::vector<json> docs = {play(2, 8), play(-3, -9)};
  std::map<std::string, EventTolerance> tol = DefaultEventTolerances();
  tol["first_movement"] = ParseEventTolerance("first_movement=0.067s").second;
  const ScoreSummary s = SummarizeScores(docs, {"p1", "p2"}, tol);
  ASSERT_EQ(s.blocks.size(), 2u);
  EXPECT_EQ(FindEvent(s.blocks[0], "first_movement")->within, 1);
  EXPECT_EQ(FindEvent(s.blocks[1], "first_movement")->within, 1);
  EXPECT_DOUBLE_EQ(s.ToJson()["blocks"][1]["events"]["first_movement"]["tolerance_s"], 0.067);

  // 0.1 s is exactly 3 frames at 30 fps: -3 is within now.
  tol["first_movement"] = ParseEventTolerance("first_movement=0.1s").second;
  EXPECT_EQ(FindEvent(SummarizeScores(docs, {"p1", "p2"}, tol).blocks[0], "first_movement")->within,
            2);

  // A score file without the block's fps cannot be judged in seconds.
  std::vector<json> old = docs;
  old[1]["blocks"][0].erase("fps");
  try {
    SummarizeScores(old, {"p1", "p2"}, tol);
    ADD_FAILURE() << "no throw";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("p2: /blocks/0/fps"), std::string::npos) << e.what();
  }
}

TEST(ScoreSummary, ParsesToleranceArguments) {
  EXPECT_EQ(ParseEventTolerance("batter_leg_lift=3").second.frames, 3);
  EXPECT_FALSE(ParseEventTolerance("batter_leg_lift=3").second.InSeconds());
  const auto [name, t] = ParseEventTolerance("first_movement=0.25s");
  EXPECT_EQ(name, "first_movement");
  EXPECT_DOUBLE_EQ(t.seconds, 0.25);
  EXPECT_EQ(t.ToString(), "0.25s");
  for (const char* bad : {"first_movement", "first_movement=", "=3", "x=-1", "x=1.5", "x=abc",
                          "x=0s", "x=-0.1s", "x=s", "x=nans", "x=3 "}) {
    EXPECT_THROW(ParseEventTolerance(bad), InputError) << bad;
  }
}

TEST(ScoreSummary, BadDocumentsNameTheSourceAndPath) {
  std::vector<json> docs = ThreePlays();
  docs[1]["format"] = "legotracker.track/1";
  try {
    SummarizeScores(docs, {"a.json", "b.json", "c.json"}, DefaultEventTolerances());
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("b.json"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("/format"), std::string::npos) << e.what();
  }
  docs = ThreePlays();
  docs[0]["blocks"][0]["players"]["bat"]["swing_frames"] = "ten";
  try {
    SummarizeScores(docs, {"a.json", "b.json", "c.json"}, DefaultEventTolerances());
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/blocks/0/players/bat/swing_frames"), std::string::npos)
        << e.what();
  }
}

TEST(ScoreSummary, FindsScoreFilesInRunFoldersAndFoldersOfThem) {
  namespace fs = std::filesystem;
  const fs::path root =
      fs::temp_directory_path() / ("score_summary_test_find_" + std::to_string(::getpid()));
  fs::remove_all(root);
  fs::create_directories(root / "runs" / "b");
  fs::create_directories(root / "runs" / "a");
  fs::create_directories(root / "runs" / "empty");
  for (const char* d : {"a", "b"}) std::ofstream(root / "runs" / d / "scores.json") << "{}";
  const std::vector<std::string> found = FindScoreFiles({(root / "runs").string()});
  ASSERT_EQ(found.size(), 2u);
  EXPECT_EQ(found[0], (root / "runs" / "a" / "scores.json").string());
  EXPECT_EQ(found[1], (root / "runs" / "b" / "scores.json").string());
  EXPECT_EQ(FindScoreFiles({(root / "runs" / "b").string()}).size(), 1u);
  EXPECT_THROW(FindScoreFiles({(root / "runs" / "empty").string()}), InputError);
  EXPECT_THROW(FindScoreFiles({(root / "missing").string()}), InputError);
  fs::remove_all(root);
}

}  // namespace
}  // namespace lego
