#include "tracker/ball/gbcv_online.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <vector>

#include "tests/support/motion_candidates.h"
#include "tracker/core/input_error.h"

namespace lego {
namespace {

using Frames = std::vector<std::vector<MotionCandidate>>;

using test::BallCandidate;

// The authors' settings: min_dist 10 px, no maximum, C > 1.8, segment rule 0.4.
GbcvOptions AuthorsOptions() {
  GbcvOptions o;
  o.min_dist_px = 10;
  o.max_dist_px = 1e6;
  o.confidence_threshold = 1.8;
  o.merge_slope_tolerance = 0.4;
  o.split_by_contrast_sign = false;
  return o;
}

std::map<int, Eigen::Vector2d> PointsByFrame(const BallTrack2d& track) {
  std::map<int, Eigen::Vector2d> out;
  for (const BallObservation& p : track.points) out[p.frame] = p.pixel;
  return out;
}

TEST(GbcvOnline, StartsFromTheBestTripleAndGrowsByTheBestChild) {
  Frames frames(6);
  // The ball: 20 px steps to the right, C = 2 for every triple.
  for (int t = 0; t < 6; ++t) frames[t].push_back(BallCandidate(t, 10 + 20 * t, 50));
  // A weaker triple in frames 0-2: equal directions, steps 20 and 18, so
  // C = 1 + 18/20 = 1.9 > 1.8; the start takes the ball's C = 2.
  frames[0].push_back(BallCandidate(0, 10, 100));
  frames[1].push_back(BallCandidate(1, 30, 100));
  frames[2].push_back(BallCandidate(2, 48, 100));
  // In frame 3 a second child of the ball at (70, 53): step (20, 3) after
  // (20, 0): S_slopes = 1 - |(1,0) - (20,3)/|(20,3)|| / 2 = 0.926,
  // S_dist = 20 / 20.22 = 0.989, C = 1.915 > 1.8 but below the ball's 2.
  frames[3].push_back(BallCandidate(3, 70, 53));
  const BallTrack2d track = TrackBallOnline(frames, AuthorsOptions());
  ASSERT_EQ(track.points.size(), 6u);
  for (int t = 0; t < 6; ++t) {
    EXPECT_EQ(track.points[t].frame, t);
    EXPECT_DOUBLE_EQ(track.points[t].pixel.x(), 10 + 20 * t);
    EXPECT_DOUBLE_EQ(track.points[t].pixel.y(), 50);
    EXPECT_DOUBLE_EQ(track.points[t].confidence, 2.0);
  }
  EXPECT_DOUBLE_EQ(track.confidence, 2.0);
}

// Four segments separated by empty frames, each with 20 px steps: 1 to the
// right (frames 0-4), 2 straight down (6-9), 3 at 15 deg below the x axis
// (11-14), 4 at 30 deg (16-19).
//   2: |(0,1) - (1,0)| = 1.414 >= 0.4: dropped.
//   3: |(cos 15, sin 15) - (1,0)| = 2 sin 7.5 = 0.261 < 0.4: kept.
//   4: the trajectory's mean step direction is now (4 (1,0) + 3 (cos 15,
//      sin 15)) / 7 = (0.98540, 0.11092); |(cos 30, sin 30) - that| =
//      0.40698 >= 0.4: dropped, although it is within 2 sin 7.5 = 0.261 of
//      segment 3 alone, so the rule compares with the whole trajectory.
TEST(GbcvOnline, DropsASegmentWhoseMeanDirectionDiffersByPointFourOrMore) {
  Frames frames(20);
  auto segment = [&](int first, int last, Eigen::Vector2d start, double angle_deg) {
    const Eigen::Vector2d step =
        20 * Eigen::Vector2d(std::cos(angle_deg * M_PI / 180), std::sin(angle_deg * M_PI / 180));
    for (int t = first; t <= last; ++t) {
      const Eigen::Vector2d p = start + (t - first) * step;
      frames[t].push_back(BallCandidate(t, p.x(), p.y()));
    }
  };
  segment(0, 4, {10, 50}, 0);
  segment(6, 9, {200, 20}, 90);
  segment(11, 14, {300, 100}, 15);
  segment(16, 19, {500, 100}, 30);
  const std::map<int, Eigen::Vector2d> points =
      PointsByFrame(TrackBallOnline(frames, AuthorsOptions()));
  std::vector<int> kept;
  for (const auto& [frame, p] : points) kept.push_back(frame);
  EXPECT_EQ(kept, (std::vector<int>{0, 1, 2, 3, 4, 11, 12, 13, 14}));

  // With a tolerance of 0.45, segment 4 (0.407) joins and segment 2 (1.414)
  // still does not.
  GbcvOptions loose = AuthorsOptions();
  loose.merge_slope_tolerance = 0.45;
  const std::map<int, Eigen::Vector2d> more = PointsByFrame(TrackBallOnline(frames, loose));
  EXPECT_EQ(more.size(), 13u);
  EXPECT_EQ(more.count(6), 0u);
  EXPECT_EQ(more.count(19), 1u);
}

TEST(GbcvOnline, FramesAlreadyInTheTrajectoryAreNotAddedTwice) {
  Frames frames(7);
  // A: frames 0-4 to the right from (10, 50). B: frames 3-6 to the right from
  // (300, 20). In frame 5 only B is there: A has no child (C of A's last
  // step and the jump to B is 1.02), so A ends and is kept; the best triple
  // of frames 3-5 is then B's, which grows into frame 6 and is kept too, but
  // its frames 3 and 4 are A's already.
  for (int t = 0; t <= 4; ++t) frames[t].push_back(BallCandidate(t, 10 + 20 * t, 50));
  for (int t = 3; t <= 6; ++t) frames[t].push_back(BallCandidate(t, 300 + 20 * (t - 3), 20));
  const std::map<int, Eigen::Vector2d> points =
      PointsByFrame(TrackBallOnline(frames, AuthorsOptions()));
  ASSERT_EQ(points.size(), 7u);
  EXPECT_EQ(points.at(3), Eigen::Vector2d(70, 50));
  EXPECT_EQ(points.at(4), Eigen::Vector2d(90, 50));
  EXPECT_EQ(points.at(5), Eigen::Vector2d(340, 20));
  EXPECT_EQ(points.at(6), Eigen::Vector2d(360, 20));
}

TEST(GbcvOnline, StepsOfAtMostMinDistAreNoEdges) {
  Frames frames(6);
  // 10 px steps: not more than min_dist = 10, so no triple at all.
  for (int t = 0; t < 6; ++t) frames[t].push_back(BallCandidate(t, 10 + 10 * t, 50));
  EXPECT_TRUE(TrackBallOnline(frames, AuthorsOptions()).points.empty());
  GbcvOptions lower = AuthorsOptions();
  lower.min_dist_px = 9.5;
  EXPECT_EQ(TrackBallOnline(frames, lower).points.size(), 6u);
}

TEST(GbcvOnline, RefusesACandidateInTheWrongFrameList) {
  Frames frames(3);
  frames[1].push_back(BallCandidate(2, 0, 0));
  EXPECT_THROW(TrackBallOnline(frames, AuthorsOptions()), InputError);
}

}  // namespace
}  // namespace lego
