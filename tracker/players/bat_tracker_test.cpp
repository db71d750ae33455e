#include "tracker/players/bat_tracker.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "tracker/core/input_error.h"

namespace lego {
namespace {

using Frames = std::vector<std::vector<MotionCandidate>>;

const Eigen::Vector2d kWrists(600.3, 400.2);
constexpr double kGrip = 10;     // wrists to the bat's base, px
constexpr double kLength = 150;  // bat length, px
constexpr double kDegPerFrame = 12;
constexpr int kSwingStart = 10, kSwingEnd = 30;
constexpr int kFrames = 40;

double Deg(double d) { return d * std::acos(-1.0) / 180; }

// The bat's base and tip at frame t: it rests at -120 deg until the swing,
// then rotates about the wrists by 12 deg per frame.
struct Segment {
  Eigen::Vector2d base, tip;
};
Segment BatAt(int t) {
  const double a = Deg(-120 + kDegPerFrame * std::max(0, t - kSwingStart));
  const Eigen::Vector2d u(std::cos(a), std::sin(a));
  return {kWrists + kGrip * u, kWrists + (kGrip + kLength) * u};
}

// An FMO-C-like candidate: the bounding box of the pixels of a one-pixel line
// from a to b, rasterised at subpixel precision.
MotionCandidate LineCandidate(int frame, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  cv::Mat mask = cv::Mat::zeros(720, 1280, CV_8UC1);
  constexpr int kShift = 4;
  auto fix = [](const Eigen::Vector2d& p) {
    return cv::Point(static_cast<int>(std::lround(p.x() * 16)),
                     static_cast<int>(std::lround(p.y() * 16)));
  };
  cv::line(mask, fix(a), fix(b), 255, 1, cv::LINE_8, kShift);
  MotionCandidate c;
  c.frame = frame;
  c.box = cv::boundingRect(mask);
  c.area_px = cv::countNonZero(mask);
  c.centroid = 0.5 * (a + b);
  return c;
}

MotionCandidate BoxCandidate(int frame, int x, int y, int w, int h) {
  MotionCandidate c;
  c.frame = frame;
  c.box = cv::Rect(x, y, w, h);
  c.area_px = w * h;
  c.centroid = Eigen::Vector2d(x + 0.5 * (w - 1), y + 0.5 * (h - 1));
  return c;
}

Detection Det(int frame, const std::string& category, PixelBox box, double score) {
  Detection d;
  d.frame = frame;
  d.category = category;
  d.box = box;
  d.score = score;
  return d;
}

PixelBox SegmentBox(const Segment& s) {
  return {std::min(s.base.x(), s.tip.x()), std::min(s.base.y(), s.tip.y()),
          std::max(s.base.x(), s.tip.x()), std::max(s.base.y(), s.tip.y())};
}

BodyJointSeries WristSeries() {
  BodyJointSeries s;
  s.fps = 30;
  for (int t = 0; t < kFrames; ++t) {
    std::array<Eigen::Vector2d, 12> px;
    px.fill(Eigen::Vector2d(580, 300));
    // Mean of the two wrists = kWrists.
    px[BodyJointSlot(CocoJoint::kRightWrist)] = kWrists + Eigen::Vector2d(3, -2);
    px[BodyJointSlot(CocoJoint::kLeftWrist)] = kWrists - Eigen::Vector2d(3, -2);
    s.px.push_back(px);
    std::array<bool, 12> ok;
    ok.fill(true);
    s.valid.push_back(ok);
  }
  return s;
}

// The swing scene: the still bat detected (score 0.9) in frames 0..9 but 7,
// where the detection is weak (0.3), no motion before the swing; in every swing frame
// the bat's candidate plus a far one (over 340 px from any bat box) and one on
// the batter's body (about 200 px from the wrists: within reach, but farther
// than the bat's 17.8 px steps, and over 70 px from every bat box, so never
// merged with it); at frame 20 the bat split in two halves 4 px apart.
struct Scene {
  Frames frames = Frames(kFrames);
  std::vector<Detection> detections;
  BodyJointSeries batter = WristSeries();
  Scene() {
    for (int t = 0; t < kSwingStart; ++t) {
      detections.push_back(Det(t, "bat", SegmentBox(BatAt(t)), t == 7 ? 0.3 : 0.9));
    }
    for (int t = 0; t < 5; ++t) {
      detections.push_back(Det(t, "glove", {100, 100, 140, 140}, 0.95));  // not a bat
    }
    for (int t = kSwingStart; t <= kSwingEnd; ++t) {
      const Segment s = BatAt(t);
      if (t == 20) {
        const Eigen::Vector2d u = (s.tip - s.base).normalized();
        const Eigen::Vector2d mid = 0.5 * (s.base + s.tip);
        frames[t].push_back(LineCandidate(t, s.base, mid - 2 * u));
        frames[t].push_back(LineCandidate(t, mid + 2 * u, s.tip));
      } else {
        frames[t].push_back(LineCandidate(t, s.base, s.tip));
      }
      frames[t].push_back(BoxCandidate(t, 1100, 80, 40, 40));
      frames[t].push_back(BoxCandidate(t, 380, 380, 40, 40));
    }
  }
};

TEST(BatTrackerOptions, DefaultsAndBadFieldsAreNamed) {
  const BatTrackerOptions d;
  EXPECT_NO_THROW(d.Check());
  EXPECT_EQ(d.min_score, 0.6);
  EXPECT_EQ(d.max_dist_bat_lengths, 2);
  EXPECT_EQ(d.min_area_px, 1000);
  auto expect_field = [](BatTrackerOptions o, const std::string& field) {
    try {
      o.Check();
      ADD_FAILURE() << "no throw for " << field;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  BatTrackerOptions o;
  o.min_score = 1.5;
  expect_field(o, "min_score");
  o = {};
  o.max_dist_bat_lengths = 0;
  expect_field(o, "max_dist_bat_lengths");
  o = {};
  o.merge_gap_bat_lengths = -0.1;
  expect_field(o, "merge_gap_bat_lengths");
  o = {};
  o.max_lost_frames = -2;
  expect_field(o, "max_lost_frames");
  o = {};
  o.glove_max_gap_frames = -2;
  expect_field(o, "glove_max_gap_frames");
  o = {};
  o.min_area_px = 0;
  expect_field(o, "min_area_px");
  o = {};
  o.reference_height_px = 0;
  expect_field(o, "reference_height_px");
  o = {};
  o.bat_category = "";
  expect_field(o, "bat_category");
  EXPECT_THROW(TrackBat(Frames(1), {}, WristSeries(), o), InputError);
  EXPECT_THROW(TrackGlove({}, o), InputError);
}

TEST(BatTracker, FmocAreaScalesWithImageArea) {
  const BatTrackerOptions o;
  EXPECT_EQ(BatFmocOptions(o, {1920, 1080}).min_area_px, 1000);
  EXPECT_EQ(BatFmocOptions(o, {960, 540}).min_area_px, 250);
  EXPECT_EQ(BatFmocOptions(o, {1280, 720}).min_area_px, 444);  // 1000 * 4/9
  EXPECT_EQ(BatFmocOptions(o, {10, 10}).min_area_px, 1);
  EXPECT_EQ(BatFmocOptions(o, {1280, 720}).k, 1);
  EXPECT_THROW(BatFmocOptions(o, {0, 720}), InputError);
}

TEST(BatTracker, HandWorkedEnds) {
  // Box (0, 0)-(100, 50), wrists below-left: base (0, 50), tip (100, 0).
  BatEnds e = BatEndsFromBox({0, 0, 100, 50}, {-10, 60});
  EXPECT_EQ(e.base_px, Eigen::Vector2d(0, 50));
  EXPECT_EQ(e.tip_px, Eigen::Vector2d(100, 0));
  e = BatEndsFromBox({0, 0, 100, 50}, {90, 10});
  EXPECT_EQ(e.base_px, Eigen::Vector2d(100, 0));
  EXPECT_EQ(e.tip_px, Eigen::Vector2d(0, 50));
  // A component covering pixels x 10..19, y 5..7.
  MotionCandidate c;
  c.box = cv::Rect(10, 5, 10, 3);
  const PixelBox b = MotionCandidateBox(c);
  EXPECT_EQ(b.left, 10);
  EXPECT_EQ(b.right, 19);
  EXPECT_EQ(b.top, 5);
  EXPECT_EQ(b.bottom, 7);
}

TEST(BatTracker, FollowsTheRotatingBatAndIgnoresClutter) {
  const Scene scene;
  // The paper's corners for both ends: the candidates cover the whole bat.
  BatTrackerOptions corners;
  corners.motion_base_at_wrists = false;
  const BatTrack track = TrackBat(scene.frames, scene.detections, scene.batter, corners);
  EXPECT_NEAR(track.bat_length_px, kLength, 1e-9);  // the detection box's diagonal
  EXPECT_NEAR(track.max_dist_px, 2 * kLength, 1e-9);
  std::vector<int> expected_frames;
  for (int t = 0; t <= kSwingEnd; ++t) {
    if (t != 7) expected_frames.push_back(t);
  }
  std::vector<int> frames;
  for (const BatObservation& o : track.points) frames.push_back(o.frame);
  ASSERT_EQ(frames, expected_frames);
  for (const BatObservation& o : track.points) {
    SCOPED_TRACE(o.frame);
    EXPECT_EQ(o.source, o.frame < kSwingStart ? BatObservation::Source::kDetector
                                              : BatObservation::Source::kMotion);
    const Segment truth = BatAt(o.frame);
    ASSERT_TRUE(o.ends);
    EXPECT_LE((o.ends->base_px - truth.base).norm(), 1.0);
    EXPECT_LE((o.ends->tip_px - truth.tip).norm(), 1.0);
  }
}

TEST(BatTracker, MotionOfTheOuterBatAloneTakesTheBaseAtTheWrists) {
  // FMO-C finds only the fast outer half of the swinging bat (the knob end
  // barely moves between frames): candidates from the bat's middle to its
  // tip. The tip is still the far corner; the base is the wrists' point.
  Scene scene;
  for (int t = kSwingStart; t <= kSwingEnd; ++t) {
    const Segment s = BatAt(t);
    scene.frames[t].clear();
    scene.frames[t].push_back(LineCandidate(t, 0.5 * (s.base + s.tip), s.tip));
  }
  const BatTrack track = TrackBat(scene.frames, scene.detections, scene.batter, {});
  BatTrackerOptions corners;
  corners.motion_base_at_wrists = false;
  const BatTrack paper = TrackBat(scene.frames, scene.detections, scene.batter, corners);
  ASSERT_EQ(track.points.size(), paper.points.size());
  int motion = 0;
  for (size_t i = 0; i < track.points.size(); ++i) {
    const BatObservation& o = track.points[i];
    if (o.source != BatObservation::Source::kMotion) continue;
    SCOPED_TRACE(o.frame);
    ++motion;
    const Segment truth = BatAt(o.frame);
    ASSERT_TRUE(o.ends && paper.points[i].ends);
    EXPECT_LE((o.ends->tip_px - truth.tip).norm(), 1.0);
    EXPECT_LE((o.ends->base_px - kWrists).norm(), 1e-9);  // kGrip = 10 px from the true base
    // The paper's nearest corner is the bat's middle, half a bat away.
    EXPECT_GT((paper.points[i].ends->base_px - truth.base).norm(), 0.4 * kLength);
  }
  EXPECT_EQ(motion, kSwingEnd - kSwingStart + 1);
}

TEST(BatTracker, FmocAreaFromTheBatLength) {
  const Scene scene;
  BatTrackerOptions o;
  o.min_area_bat_lengths_sq = 0.02;
  EXPECT_NEAR(BatLengthPx(scene.detections, o), kLength, 1e-9);
  EXPECT_EQ(BatLengthPx({}, o), 0);
  // 0.02 * 150^2 = 450, whatever the image size; without a bat length the
  // image-area rule.
  EXPECT_EQ(BatFmocOptions(o, {960, 540}, kLength).min_area_px, 450);
  EXPECT_EQ(BatFmocOptions(o, {1920, 1080}, kLength).min_area_px, 450);
  EXPECT_EQ(BatFmocOptions(o, {960, 540}, 0).min_area_px, 250);
  BatTrackerOptions by_image;
  by_image.min_area_bat_lengths_sq = 0;
  EXPECT_EQ(BatFmocOptions(by_image, {960, 540}, kLength).min_area_px, 250);
  by_image.min_area_bat_lengths_sq = -1;
  EXPECT_THROW(by_image.Check(), InputError);
}

TEST(BatTracker, LostFramesAndMissingWrists) {
  Scene scene;
  // No candidates in frames 21..24 (bat missed), wrists lost at frame 26.
  for (int t = 21; t <= 24; ++t) {
    scene.frames[t].clear();
    scene.frames[t].push_back(BoxCandidate(t, 1100, 80, 40, 40));
  }
  for (int j = 0; j < 12; ++j) scene.batter.valid[26][j] = false;
  // Over the gap the bat turns 60 deg, its centre (85 px from the wrists)
  // moving 2 * 85 * sin(30 deg) = 85 px, well within 300: picked up again.
  BatTrack track = TrackBat(scene.frames, scene.detections, scene.batter, {});
  std::vector<int> frames;
  for (const BatObservation& o : track.points) {
    frames.push_back(o.frame);
    EXPECT_EQ(o.ends.has_value(), o.frame != 26) << o.frame;
  }
  EXPECT_EQ(std::count(frames.begin(), frames.end(), 25), 1);
  EXPECT_EQ(std::count(frames.begin(), frames.end(), 22), 0);
  // Pausing after 2 lost frames: nothing after frame 20 (no detection
  // restarts it).
  BatTrackerOptions pause;
  pause.max_lost_frames = 2;
  track = TrackBat(scene.frames, scene.detections, scene.batter, pause);
  EXPECT_EQ(track.points.back().frame, 20);
  // A reach of 0.5 bat lengths (75 px) still follows the 17.8 px steps but
  // not the 85 px jump over the gap.
  BatTrackerOptions short_reach;
  short_reach.max_dist_bat_lengths = 0.5;
  track = TrackBat(scene.frames, scene.detections, scene.batter, short_reach);
  EXPECT_EQ(track.points.back().frame, 20);
}

TEST(BatTracker, NoUsableDetectionNoTrack) {
  Scene scene;
  for (Detection& d : scene.detections) d.score = 0.5;
  EXPECT_TRUE(TrackBat(scene.frames, scene.detections, scene.batter, {}).points.empty());
  BatTrackerOptions low;
  low.min_score = 0.5;
  EXPECT_FALSE(TrackBat(scene.frames, scene.detections, scene.batter, low).points.empty());
  Frames bad(3);
  bad[1].push_back(BoxCandidate(2, 0, 0, 5, 5));
  EXPECT_THROW(TrackBat(bad, scene.detections, scene.batter, {}), InputError);
}

TEST(GloveTracker, HandWorkedInterpolation) {
  std::vector<Detection> d = {
      Det(10, "glove", {100, 200, 140, 240}, 0.8),
      Det(12, "glove", {0, 0, 10, 10}, 0.3),  // below min_score
      Det(14, "glove", {108, 196, 148, 236}, 0.9),
      Det(14, "glove", {500, 500, 540, 540}, 0.7),  // not the best of frame 14
      Det(15, "glove", {110, 195, 150, 235}, 0.9),
      Det(12, "bat", {0, 0, 50, 50}, 0.99),
  };
  const std::vector<GloveObservation> g = TrackGlove(d, {});
  ASSERT_EQ(g.size(), 6u);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(g[i].frame, 10 + i);
  EXPECT_FALSE(g[0].interpolated);
  EXPECT_TRUE(g[1].interpolated && g[2].interpolated && g[3].interpolated);
  EXPECT_FALSE(g[4].interpolated);
  // Frame 11 is 1/4 of the way from frame 10 to frame 14.
  EXPECT_DOUBLE_EQ(g[1].box.left, 102);
  EXPECT_DOUBLE_EQ(g[1].box.top, 199);
  EXPECT_DOUBLE_EQ(g[1].box.right, 142);
  EXPECT_DOUBLE_EQ(g[1].box.bottom, 239);
  EXPECT_DOUBLE_EQ(g[2].centre_px.x(), 124);  // (104 + 144) / 2
  EXPECT_DOUBLE_EQ(g[2].centre_px.y(), 218);  // (198 + 238) / 2
  EXPECT_DOUBLE_EQ(g[4].box.left, 108);
  // Gaps over 2 frames are left empty.
  BatTrackerOptions o;
  o.glove_max_gap_frames = 2;
  const std::vector<GloveObservation> h = TrackGlove(d, o);
  ASSERT_EQ(h.size(), 3u);
  EXPECT_EQ(h[0].frame, 10);
  EXPECT_EQ(h[1].frame, 14);
  EXPECT_EQ(h[2].frame, 15);
}

}  // namespace
}  // namespace lego
