#include "tracker/ball/gbcv.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <vector>

#include "tests/support/motion_candidates.h"
#include "tracker/core/input_error.h"
#include "tracker/core/random_streams.h"

namespace lego {
namespace {

using Frames = std::vector<std::vector<MotionCandidate>>;

using test::BallCandidate;

// `per_frame` uniformly random candidates in a 320x180 image, every frame.
Frames Clutter(int frames, int per_frame, pcg32& rng) {
  Frames out(frames);
  for (int t = 0; t < frames; ++t) {
    for (int i = 0; i < per_frame; ++i) {
      const double x = UniformRange(rng, 0, 319);
      const double y = UniformRange(rng, 0, 179);
      out[t].push_back(BallCandidate(t, x, y));
    }
  }
  return out;
}

TEST(GbcvOptions, DefaultsAreValidAndBadFieldsAreNamed) {
  EXPECT_NO_THROW(GbcvOptions().Check());
  auto expect_field = [](GbcvOptions o, const std::string& field) {
    try {
      o.Check();
      ADD_FAILURE() << "no throw for " << field;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  GbcvOptions o;
  o.min_dist_px = -1;
  expect_field(o, "min_dist_px");
  o = GbcvOptions();
  o.max_dist_px = 5;
  expect_field(o, "max_dist_px");
  o = GbcvOptions();
  o.slope_weight = -1;
  expect_field(o, "slope_weight");
  o = GbcvOptions();
  o.confidence_threshold = -0.1;
  expect_field(o, "confidence_threshold");
  o = GbcvOptions();
  o.merge_slope_tolerance = 0;
  expect_field(o, "merge_slope_tolerance");
  o = GbcvOptions();
  o.merge_min_step_ratio = 1.5;
  expect_field(o, "merge_min_step_ratio");
  o = GbcvOptions();
  o.max_gap_frames = -1;
  expect_field(o, "max_gap_frames");
  o = GbcvOptions();
  o.contrast_sign_margin = -1;
  expect_field(o, "contrast_sign_margin");
  o = GbcvOptions();
  o.min_track_length = 2;
  expect_field(o, "min_track_length");
  EXPECT_THROW(TrackBall(Frames(3), o), InputError);
}

TEST(Gbcv, MisplacedCandidateIsNamedByFunctionAndIndex) {
  Frames frames(3);
  frames[1].push_back(BallCandidate(1, 10, 10));
  frames[1].push_back(BallCandidate(2, 30, 10));  // says frame 2, listed under frame 1
  try {
    TrackAllBallCandidates(frames, GbcvOptions());
    ADD_FAILURE() << "no throw";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "TrackAllBallCandidates: candidates_per_frame[1][1].frame");
    EXPECT_NE(std::string(e.what()).find("must equal its list index 1, got 2"), std::string::npos)
        << e.what();
  }
}

TEST(Gbcv, HandWorkedSimilarities) {
  // Unit directions (1,0) and (0,1) are sqrt(2) apart: 1 - sqrt(2)/2.
  EXPECT_NEAR(SlopeSimilarity({1, 0}, {0, 1}), 1 - std::sqrt(2.0) / 2, 1e-12);
  // Only directions matter: a long and a short step along the same line.
  EXPECT_NEAR(SlopeSimilarity({5, 0}, {0.5, 0}), 1.0, 1e-12);
  // Opposite directions are 2 apart: 0.
  EXPECT_NEAR(SlopeSimilarity({3, 4}, {-3, -4}), 0.0, 1e-12);
  // 60 degrees apart: chord 2 sin(30 deg) = 1, so 0.5.
  EXPECT_NEAR(SlopeSimilarity({1, 0}, {0.5, std::sqrt(3.0) / 2}), 0.5, 1e-12);
  EXPECT_NEAR(DistanceSimilarity(10, 20), 0.5, 1e-12);
  EXPECT_NEAR(DistanceSimilarity(20, 10), 0.5, 1e-12);
  EXPECT_NEAR(DistanceSimilarity(7, 7), 1.0, 1e-12);

  // Triple (0,0) -> (10,0) -> (10,20): steps (10,0) and (0,20).
  // C = 1 * (1 - sqrt(2)/2) + 1 * (10/20) = 1.5 - sqrt(2)/2 = 0.79289...
  const GbcvOptions options;
  EXPECT_NEAR(TripleConfidence({0, 0}, {10, 0}, {10, 20}, options), 1.5 - std::sqrt(2.0) / 2,
              1e-12);
  // Weights scale each term: a1 = 2, a2 = 0.5 -> 2 (1 - sqrt(2)/2) + 0.25.
  GbcvOptions weighted;
  weighted.slope_weight = 2;
  weighted.distance_weight = 0.5;
  EXPECT_NEAR(TripleConfidence({0, 0}, {10, 0}, {10, 20}, weighted), 2 - std::sqrt(2.0) + 0.25,
              1e-12);
  // A straight constant-step triple is perfect: C = a1 + a2 = 2.
  EXPECT_NEAR(TripleConfidence({1, 2}, {13, 7}, {25, 12}, options), 2.0, 1e-12);
}

TEST(Gbcv, ReversingTripleIsRejected) {
  // FMO-C fires at the leg, then the arm, then the leg again: equal distances
  // (S_distances = 1) but opposite directions (S_slopes = 0), so C = 1 < 1.8.
  const GbcvOptions options;
  EXPECT_NEAR(TripleConfidence({100, 100}, {130, 60}, {100, 100}, options), 1.0, 1e-12);
  Frames frames(3);
  frames[0].push_back(BallCandidate(0, 100, 100));
  frames[1].push_back(BallCandidate(1, 130, 60));
  frames[2].push_back(BallCandidate(2, 100, 100));
  EXPECT_TRUE(TrackBall(frames, options).points.empty());
  EXPECT_TRUE(TrackAllBallCandidates(frames, options).empty());
  // The same three points in a straight line at equal steps are a ball.
  frames[2][0] = BallCandidate(2, 160, 20);
  EXPECT_EQ(TrackBall(frames, options).points.size(), 3u);
}

TEST(Gbcv, SlowTrackHasNoEdges) {
  // Steps of 8 px do not exceed min_dist = 10, so no edges and no track.
  Frames frames(6);
  for (int t = 0; t < 6; ++t) frames[t].push_back(BallCandidate(t, 50 + 8 * t, 60));
  EXPECT_TRUE(TrackBall(frames, GbcvOptions()).points.empty());
  GbcvOptions permissive;
  permissive.min_dist_px = 5;
  EXPECT_EQ(TrackBall(frames, permissive).points.size(), 6u);
}

// Clutter (8 random candidates per frame, 30 frames) plus a ball moving
// 12 px/frame along a slanted line in frames 4..25, its centroid perturbed by
// Gaussian noise of `noise_px` per axis, inserted at a random list position.
struct ClutteredScene {
  Frames frames;
  std::vector<Eigen::Vector2d> truth;
  static constexpr int kFirst = 4, kLast = 25;
};
ClutteredScene MakeClutteredScene(unsigned seed, double noise_px) {
  pcg32 rng(seed, 1);
  const int n = 30;
  ClutteredScene scene{Clutter(n, 8, rng), std::vector<Eigen::Vector2d>(n)};
  const Eigen::Vector2d start(20, 30), step(12 * std::cos(0.3), 12 * std::sin(0.3));
  for (int t = ClutteredScene::kFirst; t <= ClutteredScene::kLast; ++t) {
    const double jx = StandardNormal(rng);
    const double jy = StandardNormal(rng);
    scene.truth[t] =
        start + (t - ClutteredScene::kFirst) * step + noise_px * Eigen::Vector2d(jx, jy);
    const int pos = UniformInt(rng, 0, static_cast<int>(scene.frames[t].size()));
    scene.frames[t].insert(scene.frames[t].begin() + pos,
                           BallCandidate(t, scene.truth[t].x(), scene.truth[t].y()));
  }
  return scene;
}

TEST(Gbcv, StraightTrackIsPickedExactlyFromClutter) {
  const GbcvOptions options;
  for (unsigned seed : {11u, 12u, 13u}) {
    const ClutteredScene scene = MakeClutteredScene(seed, 0.0);
    const BallTrack2d track = TrackBall(scene.frames, options);
    const int first = ClutteredScene::kFirst, last = ClutteredScene::kLast;
    ASSERT_EQ(track.points.size(), static_cast<size_t>(last - first + 1)) << "seed " << seed;
    for (size_t i = 0; i < track.points.size(); ++i) {
      const BallObservation& p = track.points[i];
      EXPECT_EQ(p.frame, first + static_cast<int>(i)) << "seed " << seed;
      EXPECT_EQ(p.pixel, scene.truth[p.frame]) << "seed " << seed << " frame " << p.frame;
      EXPECT_NEAR(p.confidence, 2.0, 1e-9);
      EXPECT_EQ(p.area_px, 29);
    }
    EXPECT_NEAR(track.confidence, 2.0, 1e-9);
  }
}

TEST(Gbcv, AThresholdAtTheLargestConfidenceFindsNoBall) {
  // A perfectly straight, even track has C = a1 + a2 = 2 exactly; C > 2
  // never holds, so nothing passes (allowed, a sweep's end), while just
  // below 2 the same track is found whole.
  const ClutteredScene scene = MakeClutteredScene(11, 0.0);
  GbcvOptions options;
  options.confidence_threshold = 2.0;
  EXPECT_TRUE(TrackAllBallCandidates(scene.frames, options).empty());
  options.confidence_threshold = 2.6;
  EXPECT_TRUE(TrackAllBallCandidates(scene.frames, options).empty());
  options.confidence_threshold = 1.999;
  EXPECT_EQ(TrackBall(scene.frames, options).points.size(),
            static_cast<size_t>(ClutteredScene::kLast - ClutteredScene::kFirst + 1));
}

TEST(Gbcv, NoisyTrackAmongClutterIsAlmostAlwaysRecovered) {
  // With 0.3 px centroid noise a true triple now and then drops below C = 1.8
  // (splitting the track; the gap merge re-joins it), and now and then a
  // clutter point happens to continue the line. Over many scenes the track
  // must still be recovered almost exactly.
  const GbcvOptions options;
  const int scenes = 200;
  const int length = ClutteredScene::kLast - ClutteredScene::kFirst + 1;
  int exact = 0, true_points = 0, clutter_points = 0;
  for (int s = 0; s < scenes; ++s) {
    const ClutteredScene scene = MakeClutteredScene(1000 + s, 0.3);
    const BallTrack2d track = TrackBall(scene.frames, options);
    int good = 0, bad = 0;
    for (const BallObservation& p : track.points) {
      const bool is_true = p.frame >= ClutteredScene::kFirst && p.frame <= ClutteredScene::kLast &&
                           p.pixel == scene.truth[p.frame];
      (is_true ? good : bad) += 1;
    }
    exact += (good == length && bad == 0);
    true_points += good;
    clutter_points += bad;
  }
  std::cout << "noisy track: exact in " << exact << " of " << scenes << " scenes, recall "
            << static_cast<double>(true_points) / (scenes * length) << ", clutter points "
            << clutter_points << "\n";
  EXPECT_GE(exact, scenes * 9 / 10);
  EXPECT_GE(true_points, scenes * length * 97 / 100);
  EXPECT_LE(clutter_points, scenes / 20);
}

TEST(Gbcv, TwoFrameGapIsMerged) {
  // Frames 0..9 and 12..21 on one line at 12 px/frame; frames 10, 11 missing.
  Frames frames(22);
  for (int t = 0; t < 22; ++t) {
    if (t == 10 || t == 11) continue;
    frames[t].push_back(BallCandidate(t, 10 + 12 * t, 150 - 4 * t));
  }
  const GbcvOptions options;
  const auto all = TrackAllBallCandidates(frames, options);
  ASSERT_EQ(all.size(), 1u);
  const BallTrack2d& track = all.front();
  ASSERT_EQ(track.points.size(), 20u);
  for (size_t i = 1; i < track.points.size(); ++i) {
    EXPECT_LT(track.points[i - 1].frame, track.points[i].frame);
  }
  EXPECT_EQ(track.points[9].frame, 9);
  EXPECT_EQ(track.points[10].frame, 12);
  EXPECT_NEAR(track.confidence, 2.0, 1e-9);

  // A gap longer than max_gap_frames is not bridged.
  GbcvOptions short_gap = options;
  short_gap.max_gap_frames = 1;
  const auto split = TrackAllBallCandidates(frames, short_gap);
  ASSERT_EQ(split.size(), 2u);
  EXPECT_EQ(split[0].points.size(), 10u);
  EXPECT_EQ(split[1].points.size(), 10u);
}

TEST(Gbcv, GapIsNotMergedWhenTheNewSegmentTurnsOrJumpsBack) {
  const GbcvOptions options;
  // After the gap the new segment heads at 90 degrees to the old one.
  Frames turn(20);
  for (int t = 0; t < 8; ++t) turn[t].push_back(BallCandidate(t, 10 + 12 * t, 100));
  for (int t = 10; t < 20; ++t) turn[t].push_back(BallCandidate(t, 130, 20 + 12 * (t - 10)));
  auto all = TrackAllBallCandidates(turn, options);
  ASSERT_EQ(all.size(), 2u);
  EXPECT_EQ(all[0].points.size(), 10u);
  EXPECT_EQ(all[1].points.size(), 8u);
  EXPECT_EQ(TrackBall(turn, options).points.front().frame, 10);

  // Same direction, but the new segment starts behind the old one's end.
  Frames behind(20);
  for (int t = 0; t < 8; ++t) behind[t].push_back(BallCandidate(t, 100 + 12 * t, 100));
  for (int t = 10; t < 20; ++t) behind[t].push_back(BallCandidate(t, 20 + 12 * (t - 10), 100));
  all = TrackAllBallCandidates(behind, options);
  EXPECT_EQ(all.size(), 2u);
}

TEST(Gbcv, BestContinuationWinsAmongSeveral) {
  // Frame 3 holds the true continuation and a near miss (C above threshold
  // but below the true one's): the track must take the true one.
  Frames frames(4);
  for (int t = 0; t < 4; ++t) frames[t].push_back(BallCandidate(t, 20 + 12 * t, 50));
  frames[3].insert(frames[3].begin(), BallCandidate(3, 20 + 12 * 3 + 1.5, 51));
  const BallTrack2d track = TrackBall(frames, GbcvOptions());
  ASSERT_EQ(track.points.size(), 4u);
  EXPECT_EQ(track.points[3].pixel, Eigen::Vector2d(56, 50));
}

// A straight ball whose FMO-C contrast flips sign every frame (what a ball and
// its shadow taking turns look like to the edges): opposite signs are never
// joined, contrasts within the margin of zero join either sign.
TEST(Gbcv, OppositeContrastsAreNotJoined) {
  auto line = [](double contrast) {
    Frames frames(12);
    for (int t = 0; t < 12; ++t) {
      frames[t].push_back(BallCandidate(t, 20.0 + 12 * t, 90));
      frames[t].back().contrast = t % 2 ? -contrast : contrast;
    }
    return frames;
  };
  const GbcvOptions split;
  EXPECT_TRUE(TrackAllBallCandidates(line(40), split).empty());
  GbcvOptions any_sign;
  any_sign.split_by_contrast_sign = false;
  ASSERT_EQ(TrackAllBallCandidates(line(40), any_sign).size(), 1u);
  EXPECT_EQ(TrackAllBallCandidates(line(40), any_sign)[0].points.size(), 12u);
  // |contrast| 3 is within the default margin of 4 grey levels: one track.
  ASSERT_EQ(TrackAllBallCandidates(line(3), split).size(), 1u);
  EXPECT_EQ(TrackAllBallCandidates(line(3), split)[0].points.size(), 12u);
  // ... and outside a margin of 2.
  GbcvOptions narrow;
  narrow.contrast_sign_margin = 2;
  EXPECT_TRUE(TrackAllBallCandidates(line(3), narrow).empty());
}

TEST(Gbcv, RejectsMislabelledFrames) {
  Frames frames(3);
  frames[1].push_back(BallCandidate(0, 10, 10));
  EXPECT_THROW(TrackBall(frames, GbcvOptions()), InputError);
}

}  // namespace
}  // namespace lego
