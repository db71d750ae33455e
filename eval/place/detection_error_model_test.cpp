#include "eval/place/detection_error_model.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "tests/support/test_util.h"
#include "tracker/core/input_error.h"

namespace lego {
namespace {

using ::testing::HasSubstr;

DetectionSample Sample(double radius, double blur, bool detected, Eigen::Vector2d error = {0, 0}) {
  DetectionSample s;
  s.radius_px = radius;
  s.blur_px = blur;
  s.detected = detected;
  s.error_px = error;
  return s;
}

// Oracle: hand-worked cells. Four detections at unit distance in the four
// axis directions: mean |e|^2 = 1, so the per-axis sd is sqrt(1 / 2); one
// miss among five frames: share 4 / 5. A second cell: errors (3, 4) and
// (0, 0): mean |e|^2 = 12.5, sd sqrt(6.25) = 2.5, share 2 / 2.
TEST(DetectionErrorModel, FitsPerCellSdAndShare) {
  DetectionErrorModel bins;
  bins.radius_edges_px = {0, 2, 4};
  bins.blur_edges_px = {0, 10, 20};
  bins.min_samples = 1;
  std::vector<DetectionSample> samples = {
      Sample(1, 1, true, {1, 0}),  Sample(1.5, 2, true, {0, 1}), Sample(0.5, 9, true, {-1, 0}),
      Sample(1, 3, true, {0, -1}), Sample(1.9, 0, false),        Sample(3, 50, true, {3, 4}),
      Sample(10, 12, true, {0, 0})};
  const DetectionErrorModel m = FitDetectionErrorModel(samples, bins);
  ASSERT_EQ(m.cells.size(), 2u);
  ASSERT_EQ(m.cells[0].size(), 2u);
  EXPECT_EQ(m.cells[0][0].frames, 5);
  EXPECT_EQ(m.cells[0][0].detections, 4);
  EXPECT_NEAR(m.cells[0][0].sigma_px, std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(m.cells[0][0].detect_share, 0.8, 1e-12);
  // Beyond the last edge falls into the last bin on both axes.
  EXPECT_EQ(m.cells[1][1].frames, 2);
  EXPECT_NEAR(m.cells[1][1].sigma_px, 2.5, 1e-12);
  EXPECT_NEAR(m.cells[1][1].detect_share, 1.0, 1e-12);
  EXPECT_EQ(m.cells[0][1].frames, 0);

  // Lookups: own cell; an empty cell borrows its nearest populated one
  // (distance 1 to both; ties go to the smaller blur, then radius).
  EXPECT_NEAR(m.Lookup(1, 1).sigma_px, std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(m.Lookup(30, 30).sigma_px, 2.5, 1e-12);
  EXPECT_NEAR(m.Lookup(1, 30).sigma_px, std::sqrt(0.5), 1e-12);

  // A cell of enough frames without one detection: share 0 (not borrowed),
  // the sd from the nearest cell that has detections.
  std::vector<DetectionSample> misses = samples;
  for (int i = 0; i < 3; ++i) misses.push_back(Sample(3, 1, false));
  DetectionErrorModel strict = bins;
  strict.min_samples = 2;
  const DetectionErrorModel n = FitDetectionErrorModel(misses, strict);
  EXPECT_EQ(n.cells[1][0].frames, 3);
  EXPECT_EQ(n.Lookup(3, 1).detect_share, 0.0);
  EXPECT_NEAR(n.Lookup(3, 1).sigma_px, std::sqrt(0.5), 1e-12);
}

TEST(DetectionErrorModel, JsonRoundTripAndStrictReading) {
  DetectionErrorModel bins;
  bins.min_samples = 2;
  std::vector<DetectionSample> samples;
  for (int i = 0; i < 10; ++i) samples.push_back(Sample(2.5, 5, i % 3 != 0, {0.3 * i, -0.1 * i}));
  const DetectionErrorModel m = FitDetectionErrorModel(samples, bins);
  const DetectionErrorModel back = DetectionErrorModel::FromJson(m.ToJson(), "m.json");
  EXPECT_EQ(back.ToJson(), m.ToJson());

  nlohmann::json bad = m.ToJson();
  bad["cells"][3][2]["detect_share"] = 2;
  EXPECT_THAT(lego::testing::InputErrorText([&] { DetectionErrorModel::FromJson(bad, "m.json"); }),
              HasSubstr("cells/3/2/detect_share"));
  bad = m.ToJson();
  bad["cells"][0].erase(0);
  EXPECT_THAT(lego::testing::InputErrorText([&] { DetectionErrorModel::FromJson(bad, "m.json"); }),
              HasSubstr("m.json"));
  bad = m.ToJson();
  bad["blur_edges_px"] = {0, 5, 3};
  EXPECT_THAT(lego::testing::InputErrorText([&] { DetectionErrorModel::FromJson(bad, "m.json"); }),
              HasSubstr("blur_edges_px/2"));
  bad = m.ToJson();
  bad["sigma"] = 1;
  EXPECT_THAT(lego::testing::InputErrorText([&] { DetectionErrorModel::FromJson(bad, "m.json"); }),
              HasSubstr("sigma"));
}

// Oracle: a hand-built truth of four frames. Frame 0: in the hand (not in
// flight), frame 1: a detection 1 px across the streak (a hit, error
// measured from the mid-exposure centre), frame 2: one 6 px away (a miss:
// beyond 4 px), frame 3: no detection; frame 4 mostly hidden (not a frame).
TEST(DetectionErrorModel, SamplesAreTheScoringsPositives) {
  BlockTruth truth;
  truth.frames.resize(5);
  for (int i = 0; i < 5; ++i) {
    BallFrameTruth& b = truth.frames[i].ball;
    b.in_flight = i > 0;
    b.in_image = true;
    b.visible_share = i == 4 ? 0.2 : 1.0;
    b.pixel = {100.0 + 10 * i, 50};
    b.streak_start_px = b.pixel - Eigen::Vector2d(3, 0);
    b.streak_end_px = b.pixel + Eigen::Vector2d(3, 0);
    b.radius_px = 2;
  }
  BallTrack2d track;
  for (int f : {0, 1, 2, 4}) {
    BallObservation o;
    o.frame = f;
    o.pixel = truth.frames[f].ball.pixel + Eigen::Vector2d(f == 1 ? 2.0 : 0.0, f == 2 ? 6.0 : 1.0);
    track.points.push_back(o);
  }
  const auto s = DetectionSamplesOfBlock(truth, track, 4.0, 0.5);
  ASSERT_EQ(s.size(), 3u);
  EXPECT_TRUE(s[0].detected);
  EXPECT_NEAR((s[0].error_px - Eigen::Vector2d(2, 1)).norm(), 0, 1e-12);
  EXPECT_NEAR(s[0].blur_px, 6, 1e-12);
  EXPECT_NEAR(s[0].radius_px, 2, 1e-12);
  EXPECT_FALSE(s[1].detected);
  EXPECT_FALSE(s[2].detected);
}

TEST(DetectionErrorModel, TheShippedModelIsMeasured) {
  const DetectionErrorModel& m = DefaultDetectionErrorModel();
  EXPECT_NO_THROW(m.Check());
  // It records where it was measured, and has cells with many frames.
  EXPECT_TRUE(m.provenance.contains("sets"));
  int frames = 0;
  for (const auto& row : m.cells) {
    for (const auto& c : row) frames += c.frames;
  }
  EXPECT_GT(frames, 1000);
}

}  // namespace
}  // namespace lego
