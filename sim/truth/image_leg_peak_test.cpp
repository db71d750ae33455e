#include "sim/truth/image_leg_peak.h"

#include <gtest/gtest.h>

#include <cmath>

namespace lego {
namespace {

constexpr CocoJoint kLeg[4] = {CocoJoint::kRightKnee, CocoJoint::kRightAnkle, CocoJoint::kLeftKnee,
                               CocoJoint::kLeftAnkle};

// 20 frames of a pitcher whose four leg joints move on image parabolas
// y_j(n) = 300 + a_j (n - c_j)^2 with a = (1, 1, 2, 2), c = (4, 6, 9, 9):
// their mean is smallest at n = sum(a c) / sum(a) = 46 / 6 = 7.67, so the
// highest leg among whole frames is frame 8 (the integer nearest the vertex
// of a parabola). A catcher stands below with his legs higher in the image
// (y = 10), to show that only the role's legs count.
BlockTruth ParabolicLegs() {
  constexpr double a[4] = {1, 1, 2, 2};
  constexpr double c[4] = {4, 6, 9, 9};
  BlockTruth block;
  block.name = "cam";
  block.frame_count = 20;
  for (int n = 0; n < 20; ++n) {
    PersonFrameTruth pitcher, catcher;
    pitcher.role = "pitcher";
    catcher.role = "catcher";
    for (int j = 0; j < kNumCocoJoints; ++j) {
      pitcher.joints_px[j] = {100, 200};
      catcher.joints_px[j] = {500, 10 + n};
      pitcher.in_image[j] = catcher.in_image[j] = true;
    }
    for (int k = 0; k < 4; ++k) {
      pitcher.joints_px[static_cast<int>(kLeg[k])] = {100, 300 + a[k] * (n - c[k]) * (n - c[k])};
    }
    FrameTruth f;
    f.people = {catcher, pitcher};
    block.frames.push_back(f);
  }
  return block;
}

TEST(ImageLegPeak, MeanLegYIsTheMeanOfKneesAndAnkles) {
  PersonFrameTruth p;
  for (int j = 0; j < kNumCocoJoints; ++j) p.joints_px[j] = {0, 1000};
  p.joints_px[CocoIndex(CocoJoint::kRightKnee)].y() = 10;
  p.joints_px[CocoIndex(CocoJoint::kRightAnkle)].y() = 20;
  p.joints_px[CocoIndex(CocoJoint::kLeftKnee)].y() = 30;
  p.joints_px[CocoIndex(CocoJoint::kLeftAnkle)].y() = 60;
  ASSERT_TRUE(MeanLegImageY(p));
  EXPECT_DOUBLE_EQ(*MeanLegImageY(p), 30.0);
  p.joints_px[CocoIndex(CocoJoint::kLeftAnkle)].y() = std::nan("");
  EXPECT_FALSE(MeanLegImageY(p));
}

TEST(ImageLegPeak, FindsTheFrameNearestTheAnalyticVertex) {
  const ImageLegPeakTruth peak = FindImageLegPeak(ParabolicLegs(), "pitcher", 0, 19);
  ASSERT_TRUE(peak.frame);
  EXPECT_EQ(*peak.frame, 8);
  EXPECT_EQ(peak.status, ImageLegPeakTruth::Status::kScorable);
  EXPECT_TRUE(peak.Scorable());
}

TEST(ImageLegPeak, PeakOnTheWindowEdgeIsNotScorable) {
  // The window [0, 7] stops before the vertex: its highest leg is frame 7,
  // which may not be the peak.
  const ImageLegPeakTruth cut = FindImageLegPeak(ParabolicLegs(), "pitcher", -5, 7);
  ASSERT_TRUE(cut.frame);
  EXPECT_EQ(*cut.frame, 7);
  EXPECT_EQ(cut.status, ImageLegPeakTruth::Status::kPeakAtWindowEdge);
  EXPECT_FALSE(cut.Scorable());
  // Clipped by the video's end the same way.
  BlockTruth shorter = ParabolicLegs();
  shorter.frames.resize(9);
  EXPECT_EQ(FindImageLegPeak(shorter, "pitcher", 0, 30).status,
            ImageLegPeakTruth::Status::kPeakAtWindowEdge);
}

TEST(ImageLegPeak, LegOutOfTheImageAtThePeakIsNotScorable) {
  BlockTruth block = ParabolicLegs();
  block.frames[8].people[1].in_image[CocoIndex(CocoJoint::kLeftAnkle)] = false;
  const ImageLegPeakTruth peak = FindImageLegPeak(block, "pitcher", 0, 19);
  ASSERT_TRUE(peak.frame);
  EXPECT_EQ(*peak.frame, 8);
  EXPECT_EQ(peak.status, ImageLegPeakTruth::Status::kLegsOutOfView);
  EXPECT_FALSE(peak.Scorable());
  // Out of view at another frame does not matter.
  block = ParabolicLegs();
  block.frames[3].people[1].in_image[CocoIndex(CocoJoint::kLeftAnkle)] = false;
  EXPECT_TRUE(FindImageLegPeak(block, "pitcher", 0, 19).Scorable());
}

TEST(ImageLegPeak, NoPitcherGivesNoLegs) {
  const ImageLegPeakTruth peak = FindImageLegPeak(ParabolicLegs(), "umpire", 0, 19);
  EXPECT_FALSE(peak.frame);
  EXPECT_EQ(peak.status, ImageLegPeakTruth::Status::kNoLegs);
}

TEST(ImageLegPeak, PitcherPeakIsSearchedBetweenFirstMovementAndFootPlant) {
  Truth truth;
  truth.blocks.push_back(ParabolicLegs());
  EXPECT_EQ(PitcherImageLegPeak(truth, 0).status, ImageLegPeakTruth::Status::kNoLegs);
  truth.events = {{"pitcher_first_movement", 0.1, {2}}, {"pitcher_foot_plant", 0.5, {15}}};
  ImageLegPeakTruth peak = PitcherImageLegPeak(truth, 0);
  ASSERT_TRUE(peak.Scorable());
  EXPECT_EQ(*peak.frame, 8);
  // A foot plant at frame 6 ends the lift before the vertex.
  truth.events[1].frames = {6};
  peak = PitcherImageLegPeak(truth, 0);
  EXPECT_EQ(*peak.frame, 6);
  EXPECT_EQ(peak.status, ImageLegPeakTruth::Status::kPeakAtWindowEdge);
}

}  // namespace
}  // namespace lego
