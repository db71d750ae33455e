#include "eval/scoring/ball_scoring.h"

#include <gtest/gtest.h>

#include "tracker/core/input_error.h"

namespace lego {
namespace {

// Ten frames; the ball flies (and is visible) in frames 2..7 along the x axis,
// its streak in frame i from (10 i, 50) to (10 i + 4, 50).
BlockTruth MakeTruth() {
  BlockTruth t;
  t.name = "b";
  t.frame_count = 10;
  for (int i = 0; i < 10; ++i) {
    FrameTruth fr;
    BallFrameTruth& f = fr.ball;
    f.frame = i;
    f.in_front = true;
    f.in_image = true;
    f.in_flight = i >= 2 && i <= 7;
    f.streak_start_px = {10.0 * i, 50};
    f.streak_end_px = {10.0 * i + 4, 50};
    f.pixel = {10.0 * i + 2, 50};
    t.frames.push_back(fr);
  }
  return t;
}

TEST(BallScoring, DistanceToSegmentHandWorked) {
  EXPECT_DOUBLE_EQ(DistanceToSegment({2, 3}, {0, 0}, {4, 0}), 3.0);  // above the middle
  EXPECT_DOUBLE_EQ(DistanceToSegment({7, 4}, {0, 0}, {4, 0}), 5.0);  // past the end: 3-4-5
  EXPECT_DOUBLE_EQ(DistanceToSegment({1, 1}, {0, 0}, {0, 0}), std::sqrt(2.0));
}

TEST(BallScoring, CountsHandWorkedCase) {
  const BlockTruth truth = MakeTruth();
  std::vector<FrameDetection> dets = {
      {2, {22, 53.9}},  // 3.9 px above the streak: TP
      {3, {36, 50}},    // 2 px past the streak end: TP
      {4, {40, 45.5}},  // 4.5 px away: FP far
      {5, {52, 50}},    // on the streak: TP
      {9, {60, 80}},    // not near the ball, in a frame without the flight: FP invisible
  };
  const BallDetectionScore s = ScoreBallDetections(truth, dets, BallScoringOptions{});
  EXPECT_EQ(s.positives, 6);
  EXPECT_EQ(s.detections, 5);
  EXPECT_EQ(s.true_positives, 3);
  EXPECT_EQ(s.false_positives_far, 1);
  EXPECT_EQ(s.false_positives_invisible, 1);
  EXPECT_EQ(s.false_negatives, 3);
  EXPECT_DOUBLE_EQ(s.precision, 3.0 / 5.0);
  EXPECT_DOUBLE_EQ(s.recall, 3.0 / 6.0);
  EXPECT_NEAR(s.f1, 2 * 0.6 * 0.5 / 1.1, 1e-12);
  EXPECT_NEAR(s.rmse_px, std::sqrt((3.9 * 3.9 + 2.0 * 2.0 + 0.0) / 3.0), 1e-9);
}

TEST(BallScoring, DuplicateDetectionInOneFrameIsAFalsePositive) {
  const BlockTruth truth = MakeTruth();
  const std::vector<FrameDetection> dets = {{2, {22, 50}}, {2, {21, 50}}};
  const BallDetectionScore s = ScoreBallDetections(truth, dets, BallScoringOptions{});
  EXPECT_EQ(s.true_positives, 1);
  EXPECT_EQ(s.false_positives_far, 1);
}

TEST(BallScoring, DetectionOnTheBattedBallCountsNeitherWay) {
  BlockTruth truth = MakeTruth();
  truth.frames[8].ball.batted = true;  // frame 8: after contact, streak (80,50)-(84,50)
  const std::vector<FrameDetection> dets = {{8, {82, 51}}, {9, {82, 51}}};
  const BallDetectionScore s = ScoreBallDetections(truth, dets, BallScoringOptions{});
  EXPECT_EQ(s.ignored_on_batted_ball, 1);
  EXPECT_EQ(s.false_positives_invisible, 1);  // frame 9 holds no ball in flight
  EXPECT_DOUBLE_EQ(s.precision, 0.0);         // 0 TP of 1 counted detection
}

TEST(BallScoring, DetectionOnTheBallOutsideTheFlightCountsNeitherWay) {
  const BlockTruth truth = MakeTruth();  // frames 0, 1 (in the hand) and 8, 9 (caught)
  const std::vector<FrameDetection> dets = {
      {1, {13, 50}},  // on the ball in the hand (streak (10,50)-(14,50))
      {8, {81, 52}},  // on the caught ball, 2 px off its streak
      {0, {2, 56}},   // 6 px from the ball in the hand: not the ball
      {3, {32, 50}},  // a true positive, so that precision is defined
  };
  const BallDetectionScore s = ScoreBallDetections(truth, dets, BallScoringOptions{});
  EXPECT_EQ(s.ignored_off_flight, 2);
  EXPECT_EQ(s.false_positives_invisible, 1);
  EXPECT_EQ(s.true_positives, 1);
  EXPECT_EQ(s.positives, 6);
  EXPECT_DOUBLE_EQ(s.precision, 1.0 / 2.0);  // the two ignored detections are not counted
}

TEST(BallScoring, MostlyHiddenBallIsNotAPositive) {
  BlockTruth truth = MakeTruth();
  truth.frames[4].ball.visible_share = 0.4;  // behind the catcher: not scored
  truth.frames[5].ball.visible_share = 0.5;  // exactly the default minimum: scored
  const std::vector<FrameDetection> dets = {{4, {42, 50}}, {5, {52, 50}}};
  const BallDetectionScore s = ScoreBallDetections(truth, dets, BallScoringOptions{});
  EXPECT_EQ(s.positives, 5);
  EXPECT_EQ(s.ignored_on_hidden_ball, 1);
  EXPECT_EQ(s.true_positives, 1);
  EXPECT_DOUBLE_EQ(s.precision, 1.0);
  EXPECT_DOUBLE_EQ(s.recall, 1.0 / 5.0);

  BallScoringOptions strict;
  strict.min_visible_share = 0.6;  // frame 5 is now hidden too
  const BallDetectionScore t = ScoreBallDetections(truth, dets, strict);
  EXPECT_EQ(t.positives, 4);
  EXPECT_EQ(t.ignored_on_hidden_ball, 2);
}

TEST(BallScoring, DetectionOnTheVisiblePartOfAPartlyHiddenBallCountsNeitherWay) {
  BlockTruth truth = MakeTruth();
  truth.frames[4].ball.visible_share = 0.4;  // streak (40,50)-(44,50)
  truth.frames[4].ball.radius_px = 6;
  truth.frames[6].ball.visible_share = 0.2;  // streak (60,50)-(64,50)
  truth.frames[6].ball.radius_px = 6;
  // Frame 4: 7 px below the streak, on the ball's disk (7 <= 4 + 6).
  // Frame 6: 11 px below it, off the disk and off the 4 px margin.
  const std::vector<FrameDetection> dets = {{4, {42, 57}}, {6, {62, 61}}, {2, {22, 50}}};
  const BallDetectionScore s = ScoreBallDetections(truth, dets, BallScoringOptions{});
  EXPECT_EQ(s.ignored_on_hidden_ball, 1);
  EXPECT_EQ(s.false_positives_invisible, 1);
  EXPECT_EQ(s.true_positives, 1);
  EXPECT_DOUBLE_EQ(s.precision, 1.0 / 2.0);
}

TEST(BallScoring, DetectionOnABallEnteringTheImageCountsNeitherWay) {
  // A 100 x 80 image. In frame 7 the ball's centre is 4 px right of the
  // image (streak (102,50)-(106,50), radius 6): the strip x in [96, 100] of
  // its disk is inside. In frame 3 it is far outside (centre x = 130).
  BlockTruth truth = MakeTruth();
  truth.width_px = 100;
  truth.height_px = 80;
  for (int i : {3, 7}) {
    BallFrameTruth& f = truth.frames[i].ball;
    const double x0 = i == 7 ? 102 : 126;
    f.streak_start_px = {x0, 50};
    f.streak_end_px = {x0 + 4, 50};
    f.pixel = {x0 + 2, 50};
    f.radius_px = 6;
    f.in_image = false;
  }
  const std::vector<FrameDetection> dets = {
      {7, {98.5, 50}},  // on the visible strip, 3.5 px from the streak: ignored
      {7, {97, 50}},    // a second one, 5 px away, still on the disk: ignored
      {3, {99, 50}},    // 27 px from a ball whose disk is out of the image: FP
      {2, {22, 50}},    // a true positive
  };
  const BallDetectionScore s = ScoreBallDetections(truth, dets, BallScoringOptions{});
  EXPECT_EQ(s.positives, 4);  // frames 2, 4, 5, 6
  EXPECT_EQ(s.ignored_at_image_edge, 2);
  EXPECT_EQ(s.false_positives_invisible, 1);
  EXPECT_EQ(s.true_positives, 1);
  EXPECT_DOUBLE_EQ(s.precision, 1.0 / 2.0);

  // Without an image size (older truth files) the centre rule stays: the
  // detections on the entering ball are false positives.
  truth.width_px = truth.height_px = 0;
  const BallDetectionScore old = ScoreBallDetections(truth, dets, BallScoringOptions{});
  EXPECT_EQ(old.ignored_at_image_edge, 0);
  EXPECT_EQ(old.false_positives_invisible, 3);
}

TEST(BallScoring, RejectsAMinimumVisibleShareOutsideZeroToOne) {
  BallScoringOptions o;
  o.min_visible_share = 0;
  EXPECT_THROW(o.Check(), InputError);
  o.min_visible_share = 1.5;
  EXPECT_THROW(o.Check(), InputError);
}

TEST(BallScoring, PerfectTrackScoresOne) {
  const BlockTruth truth = MakeTruth();
  std::vector<FrameDetection> dets;
  for (int i = 2; i <= 7; ++i) dets.push_back({i, {10.0 * i + 2, 50}});
  const BallDetectionScore s = ScoreBallDetections(truth, dets, BallScoringOptions{});
  EXPECT_DOUBLE_EQ(s.f1, 1.0);
  EXPECT_DOUBLE_EQ(s.rmse_px, 0.0);
}

}  // namespace
}  // namespace lego
