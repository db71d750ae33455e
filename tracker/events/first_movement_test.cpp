#include "tracker/events/first_movement.h"

#include <gtest/gtest.h>

#include <cmath>
#include <pcg_random.hpp>
#include <set>
#include <string>
#include <vector>

#include "tracker/core/input_error.h"
#include "tracker/core/units.h"

namespace lego {
namespace {

using Frames = std::vector<std::vector<MotionCandidate>>;

constexpr int kRKnee = BodyJointSlot(CocoJoint::kRightKnee);
constexpr int kRAnkle = BodyJointSlot(CocoJoint::kRightAnkle);
constexpr int kLKnee = BodyJointSlot(CocoJoint::kLeftKnee);
constexpr int kLAnkle = BodyJointSlot(CocoJoint::kLeftAnkle);

// A standing pitcher (knees at y 300, ankles at y 380: knee-ankle distance 80)
// who lifts the left leg over frames [lift_start, lift_start + lift_frames]:
// knee and ankle rise by 60 and 90 px times sin^2(pi s), s = (t - start) /
// lift_frames, so the leg is highest exactly at lift_start + lift_frames / 2.
// The series covers frames first_frame .. first_frame + frames - 1.
BodyJointSeries Pitcher(double fps, int frames, int lift_start, int lift_frames,
                        int first_frame = 0) {
  BodyJointSeries s;
  s.fps = fps;
  s.first_frame = first_frame;
  for (int t = first_frame; t < first_frame + frames; ++t) {
    std::array<Eigen::Vector2d, 12> px;
    px[BodyJointSlot(CocoJoint::kRightShoulder)] = {480, 100};
    px[BodyJointSlot(CocoJoint::kLeftShoulder)] = {560, 100};
    px[BodyJointSlot(CocoJoint::kRightElbow)] = {470, 150};
    px[BodyJointSlot(CocoJoint::kLeftElbow)] = {570, 150};
    px[BodyJointSlot(CocoJoint::kRightWrist)] = {480, 190};
    px[BodyJointSlot(CocoJoint::kLeftWrist)] = {560, 190};
    px[BodyJointSlot(CocoJoint::kRightHip)] = {500, 200};
    px[BodyJointSlot(CocoJoint::kLeftHip)] = {540, 200};
    px[kRKnee] = {500, 300};
    px[kRAnkle] = {500, 380};
    double bump = 0;
    if (t >= lift_start && t <= lift_start + lift_frames) {
      const double u = std::sin(kPi * (t - lift_start) / lift_frames);
      bump = u * u;
    }
    px[kLKnee] = {540 + 20 * bump, 300 - 60 * bump};
    px[kLAnkle] = {540 + 10 * bump, 380 - 90 * bump};
    s.px.push_back(px);
    std::array<bool, 12> ok;
    ok.fill(true);
    s.valid.push_back(ok);
  }
  return s;
}

MotionCandidate Candidate(int frame, const Eigen::Vector2d& c) {
  MotionCandidate m;
  m.frame = frame;
  m.centroid = c;
  m.box = cv::Rect(static_cast<int>(c.x()) - 4, static_cast<int>(c.y()) - 4, 9, 9);
  m.area_px = 50;
  return m;
}

// Plants a candidate 10 px right and 5 px below the left knee in each frame.
void PlantAtLeftKnee(Frames& frames, const BodyJointSeries& s, const std::vector<int>& at) {
  for (int t : at) frames[t].push_back(Candidate(t, s.px[t][kLKnee] + Eigen::Vector2d(10, 5)));
}

// Clutter every frame: four random candidates at least 200 px from every knee
// and ankle of that frame's pose (the radius is at most 80), and one on each
// shoulder (over 200 px from the knees).
void AddClutter(Frames& frames, const BodyJointSeries& s, uint64_t seed) {
  pcg32 rng(seed, 7);
  auto u = [&](double a, double b) { return a + (b - a) * (rng() / 4294967296.0); };
  for (int t = 0; t < static_cast<int>(frames.size()); ++t) {
    frames[t].push_back(Candidate(t, s.px[t][BodyJointSlot(CocoJoint::kRightShoulder)]));
    frames[t].push_back(Candidate(t, s.px[t][BodyJointSlot(CocoJoint::kLeftShoulder)]));
    for (int n = 0; n < 4;) {
      const Eigen::Vector2d c(u(0, 1280), u(0, 720));
      bool far = true;
      for (int j : {kRKnee, kRAnkle, kLKnee, kLAnkle}) far &= (c - s.px[t][j]).norm() > 200;
      if (!far) continue;
      frames[t].push_back(Candidate(t, c));
      ++n;
    }
  }
}

std::vector<int> Range(int a, int b) {
  std::vector<int> v;
  for (int t = a; t <= b; ++t) v.push_back(t);
  return v;
}

// The scene of the main test: leg lift from frame 50 (highest at 58), motion
// planted at the knee in frames 50..66, a 4-hit twitch at 20..23, five hits
// every 3 frames at 30..42 (12 frames apart), and clutter everywhere. No five
// consecutive early hits lie within 10 frames, with or without the run's.
struct Scene {
  BodyJointSeries pitcher = Pitcher(30, 120, 50, 16);
  Frames frames = Frames(120);
  std::vector<int> planted;
  explicit Scene(const std::vector<int>& run) {
    std::vector<int> early = {20, 21, 22, 23, 30, 33, 36, 39, 42};
    planted = early;
    planted.insert(planted.end(), run.begin(), run.end());
    PlantAtLeftKnee(frames, pitcher, planted);
    AddClutter(frames, pitcher, 42);
  }
};

TEST(FirstMovementOptions, DefaultsAreThePapersAndBadFieldsAreNamed) {
  const FirstMovementOptions d;
  EXPECT_NO_THROW(d.Check());
  EXPECT_EQ(d.fmoc.k, 3);
  EXPECT_EQ(d.fmoc.min_area_px, 40);
  EXPECT_EQ(d.theta_min_length, 5);
  EXPECT_EQ(d.theta_max_apart, 10);
  EXPECT_EQ(d.refine_half_window, 10);
  EXPECT_EQ(d.leg_radius_factor, 1);
  auto expect_field = [](FirstMovementOptions o, const std::string& field) {
    try {
      o.Check();
      ADD_FAILURE() << "no throw for " << field;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  FirstMovementOptions o;
  o.leg_radius_factor = 0;
  expect_field(o, "leg_radius_factor");
  o = {};
  o.theta_min_length = 0;
  expect_field(o, "theta_min_length");
  o = {};
  o.theta_max_apart = 4;
  expect_field(o, "theta_max_apart");
  o = {};
  o.refine_half_window = -1;
  expect_field(o, "refine_half_window");
  o = {};
  o.reference_fps = 0;
  expect_field(o, "reference_fps");
  o = {};
  o.fmoc.k = 0;
  expect_field(o, "k");
  EXPECT_THROW(DetectFirstMovement(Frames(3), Pitcher(30, 3, 0, 1), o), InputError);
}

TEST(FirstMovement, FmocStepKeepsItsDurationAtOtherFrameRates) {
  const FirstMovementOptions o;
  EXPECT_EQ(FirstMovementFmocOptions(o, 30).k, 3);
  EXPECT_EQ(FirstMovementFmocOptions(o, 60).k, 6);
  EXPECT_EQ(FirstMovementFmocOptions(o, 100).k, 10);
  EXPECT_EQ(FirstMovementFmocOptions(o, 5).k, 1);  // never below 1
  EXPECT_EQ(FirstMovementFmocOptions(o, 60).min_area_px, 40);
  EXPECT_THROW(FirstMovementFmocOptions(o, 0), InputError);
}

TEST(FirstMovement, HandWorkedRadius) {
  // Knees at y 0, ankles at y 80 (distance 80) on both legs.
  std::array<Eigen::Vector2d, 12> px;
  for (auto& p : px) p = {1000, 1000};
  px[kRKnee] = {0, 0};
  px[kRAnkle] = {0, 80};
  px[kLKnee] = {40, 0};
  px[kLAnkle] = {40, 60};  // 60: mean distance (80 + 60) / 2 = 70
  std::array<bool, 12> ok;
  ok.fill(true);
  auto at = [](double x, double y) { return std::vector<MotionCandidate>{Candidate(0, {x, y})}; };
  EXPECT_TRUE(MotionAtLeg(at(-69.9, 0), px, ok, 1, 0));
  EXPECT_FALSE(MotionAtLeg(at(-70.1, 0), px, ok, 1, 0));
  EXPECT_TRUE(MotionAtLeg(at(-34.9, 80), px, ok, 0.5, 0));  // b = 0.5: radius 35
  EXPECT_FALSE(MotionAtLeg(at(-35.1, 80), px, ok, 0.5, 0));
  // Left knee lost: only the right pair counts (radius 80), measured from the
  // found joints; the left ankle at (40, 60) is 79.9 away from (119.9, 60).
  ok[kLKnee] = false;
  EXPECT_TRUE(MotionAtLeg(at(119.9, 60), px, ok, 1, 0));
  EXPECT_FALSE(MotionAtLeg(at(120.1, 60), px, ok, 1, 0));
  // No pair at all: the fallback radius, or no hit without one.
  ok[kRKnee] = false;
  EXPECT_TRUE(MotionAtLeg(at(0, 80 + 49.9), px, ok, 1, 50));
  EXPECT_FALSE(MotionAtLeg(at(0, 80 + 49.9), px, ok, 1, 0));
  EXPECT_FALSE(MotionAtLeg({}, px, ok, 1, 50));
}

TEST(FirstMovement, FindsTheLegLiftAndRefinesToTheHighestLeg) {
  Scene scene(Range(50, 66));
  const FirstMovementResult r = DetectFirstMovement(scene.frames, scene.pitcher, {});
  // Exactly the planted frames are hits: the clutter never is.
  EXPECT_EQ(r.hit_frames, scene.planted);
  ASSERT_TRUE(r.run_first_frame && r.run_last_frame);
  EXPECT_EQ(*r.run_first_frame, 50);
  EXPECT_EQ(*r.run_last_frame, 54);
  ASSERT_TRUE(r.refined_frame);
  EXPECT_EQ(*r.refined_frame, 58);  // the leg's constructed peak
  ASSERT_TRUE(r.frame);
  EXPECT_EQ(*r.frame, 58);

  FirstMovementOptions unrefined;
  unrefined.refine = false;
  const FirstMovementResult u = DetectFirstMovement(scene.frames, scene.pitcher, unrefined);
  ASSERT_TRUE(u.frame);
  EXPECT_EQ(*u.frame, 50);
  EXPECT_FALSE(u.refined_frame);

  // kHigherLeg follows the lifted leg alone: same peak.
  FirstMovementOptions higher;
  higher.leg_height = LegHeight::kHigherLeg;
  EXPECT_EQ(DetectFirstMovement(scene.frames, scene.pitcher, higher).frame, 58);
}

TEST(FirstMovement, FollowsALegStillRisingAtTheWindowEdge) {
  // A slow lift over [50, 110], highest at 80; the run is planted at the
  // first stir, 50..54, so the +-10 window [40, 60] ends while the leg still
  // rises. Following it reaches the peak; the hard window stops at its edge.
  const BodyJointSeries pitcher = Pitcher(30, 160, 50, 60);
  Frames frames(160);
  PlantAtLeftKnee(frames, pitcher, Range(50, 54));
  FirstMovementOptions follow;
  follow.follow_rising_leg = true;
  const FirstMovementResult r = DetectFirstMovement(frames, pitcher, follow);
  ASSERT_TRUE(r.run_first_frame);
  EXPECT_EQ(*r.run_first_frame, 50);
  EXPECT_EQ(r.frame, std::optional<int>(80));
  FirstMovementOptions hard;  // the default, the paper's
  hard.follow_rising_leg = false;
  EXPECT_EQ(DetectFirstMovement(frames, pitcher, hard).frame, std::optional<int>(60));
  // A run planted late, 95..99: the window [85, 105] starts while the leg is
  // already falling from its peak at 80, so the search follows it back.
  Frames late(160);
  PlantAtLeftKnee(late, pitcher, Range(95, 99));
  EXPECT_EQ(DetectFirstMovement(late, pitcher, follow).frame, std::optional<int>(80));
  EXPECT_EQ(DetectFirstMovement(late, pitcher, hard).frame, std::optional<int>(85));
}

TEST(FirstMovement, ToleratesGapsShorterThanMaxApart) {
  // Five hits spanning 7 frames (< 10).
  Scene gapped({50, 52, 53, 55, 57});
  FirstMovementResult r = DetectFirstMovement(gapped.frames, gapped.pitcher, {});
  ASSERT_TRUE(r.run_first_frame);
  EXPECT_EQ(*r.run_first_frame, 50);
  EXPECT_EQ(*r.run_last_frame, 57);
  EXPECT_EQ(r.frame, 58);
  // 9 frames apart: still less than theta_max_apart.
  Scene edge({50, 52, 54, 56, 59});
  r = DetectFirstMovement(edge.frames, edge.pitcher, {});
  EXPECT_EQ(r.run_first_frame, 50);
}

TEST(FirstMovement, RejectsRunsTooShortOrTooSpread) {
  // Four hits: fewer than theta_min_length (and the early twitches too).
  Scene short_run(Range(50, 53));
  FirstMovementResult r = DetectFirstMovement(short_run.frames, short_run.pitcher, {});
  EXPECT_FALSE(r.frame);
  EXPECT_FALSE(r.run_first_frame);
  // Five hits whose first and last are exactly theta_max_apart = 10 apart.
  Scene spread({50, 52, 54, 56, 60});
  r = DetectFirstMovement(spread.frames, spread.pitcher, {});
  EXPECT_FALSE(r.frame);
  // A larger radius does not help when the motion is too sparse.
  FirstMovementOptions wide;
  wide.leg_radius_factor = 1.5;  // radius 120, still short of the clutter
  Scene sparse({50, 53, 56, 59, 62});
  EXPECT_FALSE(DetectFirstMovement(sparse.frames, sparse.pitcher, wide).frame);
}

TEST(FirstMovement, WindowsScaleWithFrameRate) {
  // The same delivery filmed at 60 fps: lift from frame 100, highest at 116,
  // motion at the knee in every frame 100..132, and an 8-frame twitch at
  // 40..47 (0.13 s: a run at 30 fps would need 5 of 10 frames, here 10 of 20).
  BodyJointSeries pitcher = Pitcher(60, 240, 100, 32);
  Frames frames(240);
  std::vector<int> planted = Range(40, 47);
  for (int t : Range(100, 132)) planted.push_back(t);
  PlantAtLeftKnee(frames, pitcher, planted);
  AddClutter(frames, pitcher, 43);

  const FirstMovementResult r = DetectFirstMovement(frames, pitcher, {});
  EXPECT_EQ(r.min_length_frames, 10);
  EXPECT_EQ(r.max_apart_frames, 20);
  EXPECT_EQ(r.refine_half_window_frames, 20);
  EXPECT_EQ(r.run_first_frame, 100);
  EXPECT_EQ(r.frame, 116);

  // Taken as frames at 60 fps unscaled, the twitch is a run of 5.
  FirstMovementOptions unscaled;
  unscaled.reference_fps = 60;
  unscaled.refine = false;
  EXPECT_EQ(DetectFirstMovement(frames, pitcher, unscaled).run_first_frame, 40);
}

TEST(FirstMovement, FramesOutsideTheSeriesAreNeverHits) {
  // Joints cover frames 60..119 only; motion at (545, 375) in frames 50..70,
  // 45.3 px from the right ankle, which never moves, while the radius is at
  // least (80 + 55) / 2 = 67.5 (the lifted leg's pair shrinks to 55 px).
  const BodyJointSeries late = Pitcher(30, 60, 50, 16, /*first_frame=*/60);
  Frames frames(120);
  for (int t : Range(50, 70)) frames[t].push_back(Candidate(t, {545, 375}));
  const FirstMovementResult r = DetectFirstMovement(frames, late, {});
  EXPECT_EQ(r.hit_frames, Range(60, 70));
  EXPECT_EQ(r.run_first_frame, 60);
}

TEST(FirstMovement, RejectsCandidatesFiledUnderTheWrongFrame) {
  Frames frames(5);
  frames[2].push_back(Candidate(3, {0, 0}));
  EXPECT_THROW(DetectFirstMovement(frames, Pitcher(30, 5, 0, 1), {}), InputError);
  BodyJointSeries bad = Pitcher(30, 5, 0, 1);
  bad.valid.pop_back();
  EXPECT_THROW(DetectFirstMovement(Frames(5), bad, {}), InputError);
}

}  // namespace
}  // namespace lego

namespace lego {
namespace {

TEST(ParabolaVertexFrame, ExactParabolaGivesItsRoundedVertex) {
  // y = 2 (f - 10.3)^2 + 5 sampled at 0..20: vertex 10.3, frame 10, found
  // from a window centred off the vertex as well.
  std::vector<int> frames;
  std::vector<double> y;
  for (int f = 0; f <= 20; ++f) {
    frames.push_back(f);
    y.push_back(2 * (f - 10.3) * (f - 10.3) + 5);
  }
  EXPECT_EQ(ParabolaVertexFrame(frames, y, 10, 4), std::optional<int>(10));
  EXPECT_EQ(ParabolaVertexFrame(frames, y, 12, 5), std::optional<int>(10));
  // Only frames 7..17 enter with h = 12, w = 5: moving a sample outside does
  // nothing.
  std::vector<double> outlier = y;
  outlier[2] = -100;
  EXPECT_EQ(ParabolaVertexFrame(frames, outlier, 12, 5), std::optional<int>(10));
}

TEST(ParabolaVertexFrame, NoMinimumInsideTheWindowGivesNothing) {
  std::vector<int> frames;
  std::vector<double> down, far;
  for (int f = 0; f <= 20; ++f) {
    frames.push_back(f);
    down.push_back(-(f - 10.0) * (f - 10.0));  // a maximum of y: the leg lowest
    far.push_back((f - 30.0) * (f - 30.0));    // vertex at 30, outside [7, 17]
  }
  EXPECT_FALSE(ParabolaVertexFrame(frames, down, 10, 5));
  EXPECT_FALSE(ParabolaVertexFrame(frames, far, 12, 5));
  EXPECT_FALSE(ParabolaVertexFrame({9, 10}, {1, 0}, 10, 5));  // two samples
}

TEST(FirstMovement, PeakFitKeepsASymmetricPeak) {
  // The sin^2 lift is symmetric about its peak 58: the fitted vertex over
  // the frames within 5 of it is 58 exactly.
  Scene scene(Range(50, 66));
  FirstMovementOptions fit;
  fit.peak_fit_half_window = 5;
  const FirstMovementResult r = DetectFirstMovement(scene.frames, scene.pitcher, fit);
  EXPECT_EQ(r.peak_fit_half_window_frames, 5);
  EXPECT_EQ(r.highest_leg_frame, std::optional<int>(58));
  EXPECT_EQ(r.frame, std::optional<int>(58));
  fit.peak_fit_half_window = -1;
  EXPECT_THROW(fit.Check(), InputError);
}

}  // namespace
}  // namespace lego
