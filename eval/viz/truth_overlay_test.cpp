#include "eval/viz/truth_overlay.h"

#include <gtest/gtest.h>

#include <cmath>

namespace lego {
namespace {

TEST(TruthOverlay, DrawsAtTheTrueJointsAndLeavesTheRestAlone) {
  BlockTruth block;
  FrameTruth f;
  PersonFrameTruth p;
  p.role = "batter";
  for (int j = 0; j < kNumCocoJoints; ++j) {
    p.joints_px[j] = {std::nan(""), std::nan("")};  // behind the camera: not drawn
  }
  p.joints_px[CocoIndex(CocoJoint::kNeck)] = {20, 20};
  p.joints_px[CocoIndex(CocoJoint::kRightShoulder)] = {40, 20};
  p.box_px = {20, 20, 40, 20};
  f.people.push_back(p);
  BatFrameTruth bat;
  bat.knob_px = {10, 60};
  bat.tip_px = {50, 60};
  f.bat = bat;
  block.frames.push_back(f);

  cv::Mat image(80, 100, CV_8UC3, cv::Scalar(0, 0, 0));
  DrawTruthOverlay(block, 0, &image);
  auto lit = [&](int x, int y) { return image.at<cv::Vec3b>(y, x) != cv::Vec3b(0, 0, 0); };
  EXPECT_TRUE(lit(20, 20));  // neck
  EXPECT_TRUE(lit(30, 20));  // on the neck-shoulder limb
  EXPECT_TRUE(lit(30, 60));  // on the bat
  EXPECT_FALSE(lit(90, 5));  // far from everything
  EXPECT_FALSE(lit(30, 40));
  // A frame outside the block draws nothing.
  cv::Mat untouched(80, 100, CV_8UC3, cv::Scalar(0, 0, 0));
  DrawTruthOverlay(block, 5, &untouched);
  EXPECT_EQ(cv::countNonZero(untouched.reshape(1)), 0);
}

}  // namespace
}  // namespace lego
