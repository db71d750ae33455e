#include "tracker/core/pose_types.h"

#include <gtest/gtest.h>

namespace lego {
namespace {

TEST(PixelBox, SizeAndCentre) {
  const PixelBox b{2, 3, 10, 7};
  EXPECT_EQ(b.Width(), 8);
  EXPECT_EQ(b.Height(), 4);
  EXPECT_EQ(b.Area(), 32);
  EXPECT_EQ(b.Centre(), Eigen::Vector2d(6, 5));
  // An inverted box has no size.
  const PixelBox inverted{10, 7, 2, 3};
  EXPECT_EQ(inverted.Width(), 0);
  EXPECT_EQ(inverted.Area(), 0);
}

TEST(PixelBox, PaddedGrowsAndShrinksWithoutInverting) {
  const PixelBox b{0, 0, 10, 4};
  const PixelBox grown = b.Padded(2);
  EXPECT_EQ(grown.left, -2);
  EXPECT_EQ(grown.top, -2);
  EXPECT_EQ(grown.right, 12);
  EXPECT_EQ(grown.bottom, 6);
  const PixelBox shrunk = b.Padded(-1);
  EXPECT_EQ(shrunk.left, 1);
  EXPECT_EQ(shrunk.top, 1);
  EXPECT_EQ(shrunk.right, 9);
  EXPECT_EQ(shrunk.bottom, 3);
  // Shrinking by 3: x keeps [3, 7]; y would invert ([3, 1]) and collapses on
  // the centre line y = 2.
  const PixelBox collapsed = b.Padded(-3);
  EXPECT_EQ(collapsed.left, 3);
  EXPECT_EQ(collapsed.right, 7);
  EXPECT_EQ(collapsed.top, 2);
  EXPECT_EQ(collapsed.bottom, 2);
  EXPECT_EQ(collapsed.Area(), 0);
}

TEST(IntersectionOverUnion, HandWorkedValues) {
  // Two 10x10 squares offset by (5, 5): intersection 25, union 175.
  EXPECT_DOUBLE_EQ(IntersectionOverUnion({0, 0, 10, 10}, {5, 5, 15, 15}), 25.0 / 175.0);
  // 4x2 and 4x4 boxes sharing a 2x1 patch: 2 / (8 + 16 - 2).
  EXPECT_DOUBLE_EQ(IntersectionOverUnion({0, 0, 4, 2}, {2, 1, 6, 5}), 2.0 / 22.0);
  // A 2x2 box inside a 10x10 one: 4 / 100.
  EXPECT_DOUBLE_EQ(IntersectionOverUnion({0, 0, 10, 10}, {2, 2, 4, 4}), 0.04);
  // Identical boxes.
  EXPECT_DOUBLE_EQ(IntersectionOverUnion({1, 2, 3, 5}, {1, 2, 3, 5}), 1.0);
  // Symmetric.
  EXPECT_DOUBLE_EQ(IntersectionOverUnion({5, 5, 15, 15}, {0, 0, 10, 10}), 25.0 / 175.0);
}

TEST(IntersectionOverUnion, ZeroForDisjointTouchingOrEmptyBoxes) {
  EXPECT_EQ(IntersectionOverUnion({0, 0, 1, 1}, {2, 2, 3, 3}), 0);
  EXPECT_EQ(IntersectionOverUnion({0, 0, 1, 1}, {1, 0, 2, 1}), 0);      // shared edge
  EXPECT_EQ(IntersectionOverUnion({0, 0, 0, 5}, {0, 0, 0, 5}), 0);      // zero width
  EXPECT_EQ(IntersectionOverUnion({0, 0, 10, 10}, {5, 5, 5, 5}), 0);    // a point inside
  EXPECT_EQ(IntersectionOverUnion({10, 10, 0, 0}, {0, 0, 10, 10}), 0);  // inverted
}

PersonPose PersonWith(std::initializer_list<std::pair<CocoJoint, Eigen::Vector2d>> joints) {
  PersonPose p;
  for (const auto& [j, px] : joints) {
    p.joints[static_cast<int>(j)].px = px;
    p.joints[static_cast<int>(j)].confidence = 0.9;
  }
  return p;
}

TEST(TorsoLegBox, SpansShouldersHipsKneesAnklesOnly) {
  PersonPose p = PersonWith({{CocoJoint::kRightShoulder, {100, 50}},
                             {CocoJoint::kLeftShoulder, {130, 52}},
                             {CocoJoint::kRightHip, {105, 110}},
                             {CocoJoint::kLeftAnkle, {128, 200}},
                             // Not box joints: outside the box, ignored.
                             {CocoJoint::kNose, {115, 10}},
                             {CocoJoint::kRightWrist, {60, 120}},
                             {CocoJoint::kLeftEar, {200, 30}}});
  // A joint not found (confidence 0) does not count wherever its pixel is.
  p.joints[CocoIndex(CocoJoint::kLeftKnee)].px = {0, 0};
  const auto box = TorsoLegBox(p);
  ASSERT_TRUE(box);
  EXPECT_EQ(box->left, 100);
  EXPECT_EQ(box->right, 130);
  EXPECT_EQ(box->top, 50);
  EXPECT_EQ(box->bottom, 200);
}

TEST(TorsoLegBox, NeedsTwoFoundJoints) {
  EXPECT_FALSE(TorsoLegBox(PersonPose{}));
  EXPECT_FALSE(TorsoLegBox(PersonWith({{CocoJoint::kRightHip, {1, 2}},
                                       {CocoJoint::kNose, {5, 5}},
                                       {CocoJoint::kLeftWrist, {9, 9}}})));
  const auto two =
      TorsoLegBox(PersonWith({{CocoJoint::kRightHip, {1, 2}}, {CocoJoint::kLeftAnkle, {4, 8}}}));
  ASSERT_TRUE(two);
  EXPECT_EQ(two->Area(), 18);
}

}  // namespace
}  // namespace lego
