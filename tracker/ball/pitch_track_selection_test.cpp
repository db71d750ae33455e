#include "tracker/ball/pitch_track_selection.h"

#include <gtest/gtest.h>

#include <string>
#include <utility>
#include <vector>

#include "tracker/core/input_error.h"

namespace lego {
namespace {

// A track of the projections of a straight 3D path from `a` to `b`, one point
// per frame from `first_frame`, `n` points.
BallTrack2d ProjectedTrack(const Camera& cam, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                           int first_frame, int n) {
  BallTrack2d t;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d p = a + (b - a) * (static_cast<double>(i) / (n - 1));
    const auto px = cam.ProjectToPixel(p);
    EXPECT_TRUE(px);
    BallObservation o;
    o.frame = first_frame + i;
    o.pixel = *px;
    t.points.push_back(o);
  }
  t.confidence = 1.9;
  return t;
}

struct Fixture {
  Camera home = Camera::LookAt("home", {0.6, -22.0, 13.0}, {0.0, 5.0, 1.2}, 960, 540, 27.0);
  Camera first = Camera::LookAt("first", {22.0, 8.5, 9.5}, {0.0, 8.2, 1.0}, 960, 540, 40.0);
  // A pitch from a release off the centre line to the plate (not exactly the
  // corridor's ends), 50 frames; a batted ball from the plate toward left
  // centre field, 80 frames (longer, later); a foul straight back over the
  // catcher, 60 frames.
  std::vector<BallTrack2d> Tracks(const Camera& cam) const {
    return {ProjectedTrack(cam, {0.0, 0.8, 1.0}, {-25.0, 60.0, 25.0}, 190, 80),
            ProjectedTrack(cam, {-0.5, 16.5, 1.75}, {0.2, 0.5, 0.6}, 136, 50),
            ProjectedTrack(cam, {0.0, 0.3, 0.9}, {0.5, -8.0, 6.0}, 190, 30)};
  }
};

TEST(PitchTrackSelection, CalibratedPicksThePitchOverALongerBattedBall) {
  const Fixture f;
  for (const Camera* cam : {&f.home, &f.first}) {
    const PitchTrackChoice c = SelectPitchTrack(f.Tracks(*cam), cam, PitchSelectionOptions{});
    EXPECT_EQ(c.index, 1) << cam->name;
    EXPECT_EQ(c.method, "corridor") << cam->name;
    EXPECT_EQ(c.track.points.front().frame, 136);
  }
}

TEST(PitchTrackSelection, OffTakesGbcvsBestTrackWhateverItIs) {
  const Fixture f;
  PitchSelectionOptions off;
  off.enabled = false;
  // The first track is the batted ball: with selection off it is "the pitch".
  const PitchTrackChoice c = SelectPitchTrack(f.Tracks(f.home), &f.home, off);
  EXPECT_EQ(c.index, 0);
  EXPECT_EQ(c.track.points.front().frame, 190);
}

TEST(PitchTrackSelection, CalibratedFallsBackToTheLongestWhenNothingFollowsTheCorridor) {
  const Fixture f;
  std::vector<BallTrack2d> tracks = f.Tracks(f.home);
  tracks.erase(tracks.begin() + 1);  // no pitch
  const PitchTrackChoice c = SelectPitchTrack(tracks, &f.home, PitchSelectionOptions{});
  EXPECT_EQ(c.index, 0);
  EXPECT_EQ(c.method, "longest");
}

TEST(PitchTrackSelection, MotionAlongTheCorridorDirectionButAwayFromItIsNoPitch) {
  const Fixture f;
  // Parallel to the pitch, 6 m to the side (seen from behind home: beside the
  // corridor) or 5 m above it (seen from first base: above it): the same image
  // direction, the wrong place.
  const std::pair<const Camera*, Eigen::Vector3d> cases[] = {{&f.home, {6.0, 0.0, 0.0}},
                                                             {&f.first, {0.0, 0.0, 5.0}}};
  for (const auto& [cam, shift] : cases) {
    std::vector<BallTrack2d> tracks = {
        ProjectedTrack(*cam, Eigen::Vector3d(-0.5, 16.5, 1.75) + shift,
                       Eigen::Vector3d(0.2, 0.5, 0.6) + shift, 10, 60),
        ProjectedTrack(*cam, {-0.5, 16.5, 1.75}, {0.2, 0.5, 0.6}, 136, 40)};
    const PitchTrackChoice c = SelectPitchTrack(tracks, cam, PitchSelectionOptions{});
    EXPECT_EQ(c.index, 1) << cam->name;
  }
}

TEST(PitchTrackSelection, ABallGoingOnPastThePlateIsNoPitch) {
  const Fixture f;
  for (const Camera* cam : {&f.home, &f.first}) {
    // The pitch in 13 frames (30 fps), then a ball going on past the plate
    // toward the backstop in the pitch's direction, in view for 14 frames.
    const std::vector<BallTrack2d> tracks = {
        ProjectedTrack(*cam, {0.0, 3.0, 0.9}, {0.2, -2.0, 0.6}, 52, 14),
        ProjectedTrack(*cam, {-0.5, 16.5, 1.75}, {0.2, 0.5, 0.6}, 36, 13)};
    const PitchTrackChoice c = SelectPitchTrack(tracks, cam, PitchSelectionOptions{});
    EXPECT_EQ(c.index, 1) << cam->name;
    EXPECT_EQ(c.method, "corridor") << cam->name;
    // It follows the corridor otherwise: without the start check, the
    // longer wins.
    PitchSelectionOptions anywhere;
    anywhere.max_first_along = 1 + anywhere.along_margin;
    const PitchTrackChoice l = SelectPitchTrack(tracks, cam, anywhere);
    EXPECT_EQ(l.index, 0) << cam->name;
    EXPECT_EQ(l.method, "corridor") << cam->name;
  }
}

TEST(PitchTrackSelection, ASlowMoverAlongTheCorridorIsNoPitch) {
  const Fixture f;
  for (Camera cam : {f.home, f.first}) {
    cam.fps = 30;
    // The pitch crosses the corridor in 0.43 s (13 frames). The pitcher's
    // stride toward the plate, 2 m in 1 s (30 frames): 16.3 m of corridor
    // would take 8 s, above max_corridor_seconds.
    const std::vector<BallTrack2d> tracks = {
        ProjectedTrack(cam, {-0.5, 18.0, 1.0}, {-0.5, 16.0, 1.0}, 0, 30),
        ProjectedTrack(cam, {-0.5, 16.5, 1.75}, {0.2, 0.5, 0.6}, 36, 13)};
    EXPECT_EQ(SelectPitchTrack(tracks, &cam, PitchSelectionOptions{}).index, 1) << cam.name;
    // Admitting a 60 s crossing, the longer stride passes the corridor test.
    PitchSelectionOptions slow;
    slow.max_corridor_seconds = 60;
    const PitchTrackChoice c = SelectPitchTrack(tracks, &cam, slow);
    EXPECT_EQ(c.index, 0) << cam.name;
    EXPECT_EQ(c.method, "corridor") << cam.name;
  }
}

TEST(PitchTrackSelection, UncalibratedTakesTheEarliestLongTrack) {
  const Fixture f;
  std::vector<BallTrack2d> tracks = f.Tracks(f.home);
  // A short early flicker (10 points < half of the longest 80) does not count.
  tracks.push_back(ProjectedTrack(f.home, {10, 30, 3}, {11, 30, 3}, 5, 10));
  PitchTrackChoice c = SelectPitchTrack(tracks, nullptr, PitchSelectionOptions{});
  EXPECT_EQ(c.index, 1);
  EXPECT_EQ(c.method, "earliest_long");
  // Share 1: the longest only, the paper's plain GBCV choice.
  PitchSelectionOptions longest_only;
  longest_only.min_length_share_uncalibrated = 1.0;
  c = SelectPitchTrack(tracks, nullptr, longest_only);
  EXPECT_EQ(c.index, 0);
  EXPECT_EQ(SelectPitchTrack({}, nullptr, PitchSelectionOptions{}).method, "none");
}

TEST(PitchTrackSelection, OptionsCheckNamesTheField) {
  PitchSelectionOptions o;
  o.min_inside_share = 0;
  try {
    o.Check();
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("min_inside_share"), std::string::npos);
  }
  for (auto [field, set] : std::vector<std::pair<std::string, void (*)(PitchSelectionOptions&)>>{
           {"max_corridor_seconds", [](PitchSelectionOptions& p) { p.max_corridor_seconds = 0; }},
           {"max_first_along", [](PitchSelectionOptions& p) { p.max_first_along = -1; }}}) {
    o = {};
    set(o);
    try {
      o.Check();
      ADD_FAILURE() << field;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  }
}

TEST(PitchTrackSelection, TheBrightBallBeatsItsLongerDarkShadow) {
  const Fixture f;
  // The pitch, and its shadow on the ground 1.5 m to the side: the shadow's
  // track is longer (it is seen from release to past the plate) and darker.
  BallTrack2d ball = ProjectedTrack(f.home, {-0.5, 16.5, 1.75}, {0.2, 0.5, 0.6}, 136, 40);
  BallTrack2d shadow = ProjectedTrack(f.home, {-2.0, 16.5, 0.0}, {-1.3, 0.5, 0.0}, 134, 46);
  for (auto& p : ball.points) p.contrast = 40;
  for (auto& p : shadow.points) p.contrast = -30;
  const std::vector<BallTrack2d> tracks = {shadow, ball};
  PitchSelectionOptions options;
  EXPECT_EQ(SelectPitchTrack(tracks, &f.home, options).index, 1);
  EXPECT_EQ(SelectPitchTrack(tracks, nullptr, options).index, 1);
  options.prefer_bright_tracks = false;  // the longer wins again
  EXPECT_EQ(SelectPitchTrack(tracks, &f.home, options).index, 0);
  EXPECT_EQ(SelectPitchTrack(tracks, nullptr, options).index, 0);
}

}  // namespace
}  // namespace lego
