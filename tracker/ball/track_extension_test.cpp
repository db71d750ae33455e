#include "tracker/ball/track_extension.h"

#include <gtest/gtest.h>

#include <string>

#include "tracker/core/input_error.h"

namespace lego {
namespace {

constexpr int kFrames = 40;
constexpr int kBallArea = 10;

// The ball's image path: a parabola in the frame number, so that the
// extension's quadratic fit predicts it exactly.
Eigen::Vector2d PathAt(double f) { return {100 + 6 * f + 0.05 * f * f, 50 + 2 * f}; }
// Image step per frame along the path at frame f (its derivative's length).
double StepAt(double f) { return Eigen::Vector2d(6 + 0.1 * f, 2).norm(); }

MotionCandidate Candidate(int frame, const Eigen::Vector2d& at, int area, double contrast) {
  MotionCandidate c;
  c.frame = frame;
  c.centroid = at;
  c.area_px = area;
  c.contrast = contrast;
  c.box = cv::Rect(static_cast<int>(at.x()) - 2, static_cast<int>(at.y()) - 2, 4, 4);
  return c;
}

std::vector<std::vector<MotionCandidate>> EmptyFrames() {
  std::vector<std::vector<MotionCandidate>> frames(kFrames);
  return frames;
}

// The GBCV track: the path's candidates in frames [first, last], except `skip`.
BallTrack2d TrackOn(const std::vector<std::vector<MotionCandidate>>& frames, int first, int last,
                    int skip = -1) {
  BallTrack2d track;
  track.confidence = 1.9;
  for (int f = first; f <= last; ++f) {
    if (f == skip) continue;
    for (const MotionCandidate& c : frames[f]) {
      if ((c.centroid - PathAt(f)).norm() < 1e-9) {
        BallObservation o;
        o.frame = f;
        o.pixel = c.centroid;
        o.area_px = c.area_px;
        o.contrast = c.contrast;
        o.confidence = 1.9;
        track.points.push_back(o);
      }
    }
  }
  return track;
}

std::vector<int> FramesOf(const BallTrack2d& t) {
  std::vector<int> out;
  for (const BallObservation& p : t.points) out.push_back(p.frame);
  return out;
}

TEST(TrackExtension, GrowsBackOverEveryOtherFrameAndIgnoresTheShadow) {
  auto frames = EmptyFrames();
  for (int f = 0; f < kFrames; ++f) {
    // The ball: found by FMO-C in every frame from 20 on, only in even frames before.
    if (f >= 20 || f % 2 == 0) frames[f].push_back(Candidate(f, PathAt(f), kBallArea, 40));
    // Its shadow, darker, 1 px beside the path in every frame: inside the gate.
    frames[f].push_back(Candidate(f, PathAt(f) + Eigen::Vector2d(0, 1), kBallArea, -40));
  }
  const BallTrack2d track = TrackOn(frames, 20, kFrames - 1);
  TrackExtensionStats stats;
  const BallTrack2d out = ExtendBallTrack(track, frames, {}, GbcvOptions{}, &stats);
  std::vector<int> expected = {0, 2, 4, 6, 8, 10, 12, 14, 16, 18};
  for (int f = 20; f < kFrames; ++f) expected.push_back(f);
  EXPECT_EQ(FramesOf(out), expected);
  EXPECT_EQ(stats.added_before, 10);
  EXPECT_EQ(stats.added_after, 0);
  EXPECT_EQ(stats.filled_inner, 0);
  for (const BallObservation& p : out.points) {
    SCOPED_TRACE("frame " + std::to_string(p.frame));
    EXPECT_GT(p.contrast, 0);  // never the shadow
    EXPECT_NEAR((p.pixel - PathAt(p.frame)).norm(), 0.0, 1e-9);
    EXPECT_EQ(p.extended, p.frame < 20);
    if (p.extended) {
      EXPECT_EQ(p.confidence, 0.0);
    }
  }
  EXPECT_EQ(out.confidence, track.confidence);

  // Without the polarity rule the shadow fills the odd frames (it is their
  // only candidate in the gate) and, once taken, pulls the fit toward itself.
  GbcvOptions any_sign;
  any_sign.split_by_contrast_sign = false;
  const BallTrack2d mixed = ExtendBallTrack(track, frames, {}, any_sign, &stats);
  EXPECT_EQ(stats.added_before, 20);
  int shadows = 0;
  for (const BallObservation& p : mixed.points) {
    if (p.frame % 2 == 1 && p.frame < 20) {
      EXPECT_LT(p.contrast, 0) << "frame " << p.frame;
    }
    shadows += p.contrast < 0 ? 1 : 0;
  }
  EXPECT_GE(shadows, 10);
}

TEST(TrackExtension, InnerGapTakesOnlyACandidateInsideTheGate) {
  const int gap = 30;
  // Gate at frame 30 with a share of 0.35: max(3, 0.35 * step), step =
  // |(9, 2)| = 9.22 px -> 3.23 px.
  TrackExtensionOptions options;
  options.gate_step_share = 0.35;
  const double gate = std::max(options.gate_min_px, 0.35 * StepAt(gap));
  ASSERT_GT(gate, options.gate_min_px);
  for (const double offset : {gate - 0.3, gate + 0.3}) {
    SCOPED_TRACE("offset " + std::to_string(offset));
    auto frames = EmptyFrames();
    for (int f = 10; f < kFrames; ++f) {
      const Eigen::Vector2d at =
          f == gap ? PathAt(f) + Eigen::Vector2d(0, offset) : Eigen::Vector2d(PathAt(f));
      frames[f].push_back(Candidate(f, at, kBallArea, 40));
    }
    const BallTrack2d track = TrackOn(frames, 10, kFrames - 1, gap);
    TrackExtensionStats stats;
    const BallTrack2d out = ExtendBallTrack(track, frames, options, GbcvOptions{}, &stats);
    EXPECT_EQ(stats.filled_inner, offset < gate ? 1 : 0);
    EXPECT_EQ(out.points.size(), track.points.size() + (offset < gate ? 1 : 0));
  }
}

TEST(TrackExtension, StopsAtABlobTooLargeForTheBallAndAfterTooManyMissingFrames) {
  auto frames = EmptyFrames();
  // Frames 0-4: ball and hand as one blob on the path, 6x the ball's area.
  for (int f = 0; f < 5; ++f) frames[f].push_back(Candidate(f, PathAt(f), 6 * kBallArea, 40));
  // Frames 5-9: the ball; 10-13: nothing; 14-39: the GBCV track.
  for (int f = 5; f < 10; ++f) frames[f].push_back(Candidate(f, PathAt(f), kBallArea, 40));
  for (int f = 14; f < kFrames; ++f) frames[f].push_back(Candidate(f, PathAt(f), kBallArea, 40));
  const BallTrack2d track = TrackOn(frames, 14, kFrames - 1);

  TrackExtensionStats stats;
  ExtendBallTrack(track, frames, {}, GbcvOptions{}, &stats);
  EXPECT_EQ(stats.Total(), 0);  // four missing frames in a row; the default bridges three

  TrackExtensionOptions patient;
  patient.max_missing_frames = 4;
  const BallTrack2d out = ExtendBallTrack(track, frames, patient, GbcvOptions{}, &stats);
  EXPECT_EQ(stats.added_before, 5);  // frames 5-9; the blob is too large
  EXPECT_EQ(out.points.front().frame, 5);

  patient.max_area_ratio = 0;  // no area check: the blob is taken too
  ExtendBallTrack(track, frames, patient, GbcvOptions{}, &stats);
  EXPECT_EQ(stats.added_before, 10);
}

TEST(TrackExtension, GrowsForwardToTheLastFrame) {
  auto frames = EmptyFrames();
  for (int f = 0; f < kFrames; ++f) frames[f].push_back(Candidate(f, PathAt(f), kBallArea, 40));
  const BallTrack2d track = TrackOn(frames, 0, 29);
  TrackExtensionStats stats;
  const BallTrack2d out = ExtendBallTrack(track, frames, {}, GbcvOptions{}, &stats);
  EXPECT_EQ(stats.added_after, 10);
  EXPECT_EQ(out.points.back().frame, kFrames - 1);
}

TEST(TrackExtension, DisabledOrTooShortLeavesTheTrackAlone) {
  auto frames = EmptyFrames();
  for (int f = 0; f < kFrames; ++f) frames[f].push_back(Candidate(f, PathAt(f), kBallArea, 40));
  TrackExtensionOptions off;
  off.enabled = false;
  const BallTrack2d track = TrackOn(frames, 10, 20);
  EXPECT_EQ(FramesOf(ExtendBallTrack(track, frames, off, GbcvOptions{})), FramesOf(track));
  const BallTrack2d two = TrackOn(frames, 10, 11);
  EXPECT_EQ(FramesOf(ExtendBallTrack(two, frames, {}, GbcvOptions{})), FramesOf(two));
}

TEST(TrackExtension, CheckNamesTheField) {
  auto expect_field = [](const TrackExtensionOptions& o, const std::string& field) {
    try {
      o.Check();
      FAIL() << "accepted bad " << field;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  TrackExtensionOptions o;
  o.fit_points = 1;
  expect_field(o, "fit_points");
  o = {};
  o.gate_min_px = 0;
  expect_field(o, "gate_min_px");
  o = {};
  o.gate_step_share = -1;
  expect_field(o, "gate_step_share");
  o = {};
  o.max_area_ratio = 0.5;
  expect_field(o, "max_area_ratio");
  o = {};
  o.max_missing_frames = 0;
  expect_field(o, "max_missing_frames");
}

}  // namespace
}  // namespace lego
