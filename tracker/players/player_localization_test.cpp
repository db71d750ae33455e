#include "tracker/players/player_localization.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "tests/support/test_util.h"
#include "tracker/core/input_error.h"
#include "tracker/core/random_streams.h"

namespace lego {
namespace {

using ::lego::testing::InputErrorText;
using ::testing::HasSubstr;

void Set(PersonPose& p, CocoJoint j, double x, double y) {
  p.joints[static_cast<int>(j)].px = {x, y};
  p.joints[static_cast<int>(j)].confidence = 0.8;
}

// A person whose TorsoLegBox is exactly `box`; head and wrists lie outside it
// (they must not count).
PersonPose PersonIn(const PixelBox& b) {
  const double w = b.Width(), h = b.Height();
  PersonPose p;
  Set(p, CocoJoint::kRightShoulder, b.left, b.top);
  Set(p, CocoJoint::kLeftShoulder, b.right, b.top + 2);
  Set(p, CocoJoint::kRightHip, b.left + 0.2 * w, b.top + 0.45 * h);
  Set(p, CocoJoint::kLeftHip, b.right - 0.2 * w, b.top + 0.45 * h);
  Set(p, CocoJoint::kRightKnee, b.left + 0.1 * w, b.top + 0.7 * h);
  Set(p, CocoJoint::kLeftKnee, b.right - 0.1 * w, b.top + 0.7 * h);
  Set(p, CocoJoint::kRightAnkle, b.left, b.bottom);
  Set(p, CocoJoint::kLeftAnkle, b.right, b.bottom);
  Set(p, CocoJoint::kNose, 0.5 * (b.left + b.right), b.top - 0.2 * h);
  Set(p, CocoJoint::kRightWrist, b.left - 0.4 * w, b.top + 0.5 * h);
  Set(p, CocoJoint::kLeftWrist, b.right + 0.4 * w, b.top + 0.3 * h);
  return p;
}

// The walking scene: the target (60 x 150 torso-leg box) walks right 4 px a
// frame; the umpire stands behind, close enough to be a candidate with IoU up
// to 0.42 (its box overlaps the target's rows 100-180 when aligned); a
// pitcher stands far away.
constexpr int kFrames = 60;
PixelBox TargetBox(int n) {
  const double cx = 200 + 4.0 * n;
  return {cx - 30, 100, cx + 30, 250};
}
const PixelBox kUmpire{350, 60, 410, 180};
const PixelBox kPitcher{900, 50, 940, 130};

struct Scene {
  std::vector<PoseFrame> poses;
  std::vector<int> target_index;  // per frame, -1 when the target is absent
};

Scene WalkingScene(bool shuffle) {
  Scene s;
  pcg32 rng(42, 1);
  for (int n = 0; n < kFrames; ++n) {
    std::vector<std::pair<PersonPose, bool>> people = {
        {PersonIn(kUmpire), false}, {PersonIn(TargetBox(n)), true}, {PersonIn(kPitcher), false}};
    if (shuffle) {  // Fisher-Yates on our own draws: the same on every standard library
      for (int i = static_cast<int>(people.size()) - 1; i > 0; --i) {
        std::swap(people[i], people[UniformInt(rng, 0, i)]);
      }
    }
    PoseFrame f;
    f.frame = n;
    int target = -1;
    for (size_t i = 0; i < people.size(); ++i) {
      f.people.push_back(people[i].first);
      if (people[i].second) target = static_cast<int>(i);
    }
    s.poses.push_back(f);
    s.target_index.push_back(target);
  }
  return s;
}

// The hint as the paper's metadata gives it: a box around the whole player
// (head and arms too), larger than the torso-leg box.
PixelBox HintFor(const PixelBox& torso) {
  return {torso.left - 10, torso.top - 40, torso.right + 10, torso.bottom + 10};
}

TEST(LocalizationOptions, CheckNamesTheField) {
  LocalizationOptions o;
  EXPECT_NO_THROW(o.Check());
  o.theta_min_iou = 1;
  EXPECT_THAT(InputErrorText([&] { o.Check(); }),
              HasSubstr("LocalizationOptions.theta_min_iou: must be in [0, 1)"));
  o = {};
  o.theta_max_iou = 0.05;
  EXPECT_THAT(InputErrorText([&] { o.Check(); }),
              HasSubstr("LocalizationOptions.theta_max_iou: must be in [theta_min_iou"));
  o = {};
  o.roi_padding_fraction = -0.1;
  EXPECT_THAT(InputErrorText([&] { o.Check(); }),
              HasSubstr("LocalizationOptions.roi_padding_fraction"));
  o = {};
  o.roi_min_padding_px = std::nan("");
  EXPECT_THAT(InputErrorText([&] { o.Check(); }),
              HasSubstr("LocalizationOptions.roi_min_padding_px"));
}

TEST(LocalizePlayer, FollowsTargetPastNearbyUmpire) {
  const Scene s = WalkingScene(false);
  // The umpire is a real distractor: a candidate (centre in the ROI) with an
  // IoU above theta_min in the frames where the target passes it.
  double max_umpire_iou = 0;
  for (int n = 0; n < kFrames; ++n) {
    max_umpire_iou = std::max(max_umpire_iou, IntersectionOverUnion(TargetBox(n), kUmpire));
  }
  EXPECT_GT(max_umpire_iou, 0.3);
  EXPECT_LT(max_umpire_iou, 0.5);

  const int start = 20;
  const LocalizedTrack track = LocalizePlayer(s.poses, HintFor(TargetBox(start)), start);
  ASSERT_EQ(track.frames.size(), static_cast<size_t>(kFrames));
  EXPECT_EQ(track.start_frame, start);
  EXPECT_EQ(track.NumFound(), kFrames);
  int with_umpire_candidate = 0;
  for (int n = 0; n < kFrames; ++n) {
    SCOPED_TRACE(n);
    const LocalizedFrame& f = track.frames[n];
    EXPECT_EQ(f.frame, n);
    ASSERT_TRUE(f.Found()) << LocalizationMissName(f.miss);
    EXPECT_EQ(f.person_index, s.target_index[n]);
    EXPECT_EQ(f.miss, LocalizationMiss::kNone);
    EXPECT_EQ(f.box.left, TargetBox(n).left);
    EXPECT_EQ(f.box.bottom, TargetBox(n).bottom);
    EXPECT_EQ(f.pose.joints[CocoIndex(CocoJoint::kRightAnkle)].px,
              Eigen::Vector2d(TargetBox(n).left, 250));
    // IoU with the box 4 px back: 56 * 150 / (2 * 9000 - 56 * 150).
    if (n != start) {
      EXPECT_NEAR(f.iou, 8400.0 / 9600.0, 1e-12);
    }
    if (f.candidates >= 2) ++with_umpire_candidate;
    EXPECT_LE(f.candidates, 2);  // the pitcher is never in the ROI
  }
  EXPECT_GT(with_umpire_candidate, 20);
}

TEST(LocalizePlayer, SurvivesListOrderChangingEveryFrame) {
  const Scene s = WalkingScene(true);
  int order_changes = 0;
  for (int n = 1; n < kFrames; ++n) order_changes += s.target_index[n] != s.target_index[n - 1];
  EXPECT_GT(order_changes, 20);
  const LocalizedTrack track = LocalizePlayer(s.poses, HintFor(TargetBox(0)), 0);
  for (int n = 0; n < kFrames; ++n) {
    SCOPED_TRACE(n);
    ASSERT_TRUE(track.frames[n].Found());
    EXPECT_EQ(track.frames[n].person_index, s.target_index[n]);
    EXPECT_EQ(track.frames[n].box.left, TargetBox(n).left);
  }
}

// The pose estimator merges target and umpire in frames 10-12: one entry has
// the target's right-side joints and the umpire's left-side ones, its box
// spanning both (IoU 0.71 with the target's box), beside the target's own
// entry (IoU ~1) and the umpire (0.43). Two entries exceed theta_max: the
// paper sets those frames missing instead of guessing.
TEST(LocalizePlayer, MergedDetectionIsAmbiguousNotASwap) {
  const PixelBox target{300, 100, 360, 250};
  const PixelBox umpire{320, 90, 380, 230};
  PersonPose merged = PersonIn(target);
  const PersonPose u = PersonIn(umpire);
  for (CocoJoint j : {CocoJoint::kLeftShoulder, CocoJoint::kLeftHip, CocoJoint::kLeftKnee,
                      CocoJoint::kLeftAnkle, CocoJoint::kLeftWrist}) {
    merged.joints[static_cast<int>(j)] = u.joints[static_cast<int>(j)];
  }
  const auto merged_box = TorsoLegBox(merged);
  ASSERT_TRUE(merged_box);
  EXPECT_NEAR(IntersectionOverUnion(*merged_box, target), 9000.0 / (80 * 158), 1e-12);
  EXPECT_NEAR(IntersectionOverUnion(umpire, target), 5200.0 / 12200.0, 1e-12);

  std::vector<PoseFrame> poses(25);
  std::vector<int> target_index(25);
  for (int n = 0; n < 25; ++n) {
    poses[n].frame = n;
    // The target sways 1 px left and right.
    const double dx = n % 2;
    const PixelBox t{target.left + dx, target.top, target.right + dx, target.bottom};
    if (n >= 10 && n <= 12) {
      poses[n].people = {u, merged, PersonIn(t)};
      target_index[n] = 2;
    } else {
      poses[n].people = {PersonIn(t), u};
      target_index[n] = 0;
    }
  }
  const LocalizedTrack track = LocalizePlayer(poses, HintFor(target), 0);
  for (int n = 0; n < 25; ++n) {
    SCOPED_TRACE(n);
    const LocalizedFrame& f = track.frames[n];
    if (n >= 10 && n <= 12) {
      EXPECT_FALSE(f.Found());
      EXPECT_EQ(f.miss, LocalizationMiss::kAmbiguous);
      EXPECT_EQ(f.candidates, 3);
    } else {
      ASSERT_TRUE(f.Found()) << LocalizationMissName(f.miss);
      EXPECT_EQ(f.person_index, target_index[n]);  // never the umpire
    }
  }

  // Without the ambiguity rule (theta_max = 1) the highest IoU still wins
  // here, which is the target: the rule only skips, it never picks.
  LocalizationOptions no_max;
  no_max.theta_max_iou = 1;
  const LocalizedTrack greedy = LocalizePlayer(poses, HintFor(target), 0, no_max);
  for (int n = 10; n <= 12; ++n) EXPECT_EQ(greedy.frames[n].person_index, 2);
}

TEST(LocalizePlayer, AbsentTargetIsMissingAndTrackingResumes) {
  // The target walks 2 px a frame; gone in frames 20-23.
  auto box = [](int n) {
    const double cx = 200 + 2.0 * n;
    return PixelBox{cx - 30, 100, cx + 30, 250};
  };
  std::vector<PoseFrame> poses(40);
  for (int n = 0; n < 40; ++n) {
    poses[n].frame = n;
    if (n < 20 || n > 23) poses[n].people.push_back(PersonIn(box(n)));
  }
  // Frame 21: only a person far away. Frame 22: a small person inside the
  // ROI overlapping the last target box (frame 19: [208, 268] x [100, 250])
  // by 6 x 50 px: IoU 300 / 10500 < theta_min.
  poses[21].people.push_back(PersonIn(kPitcher));
  const PixelBox small{262, 200, 292, 260};
  EXPECT_NEAR(IntersectionOverUnion(small, box(19)), 300.0 / 10500.0, 1e-12);
  poses[22].people.push_back(PersonIn(small));
  poses[22].people.push_back(PersonIn(kPitcher));

  const LocalizedTrack track = LocalizePlayer(poses, HintFor(box(0)), 0);
  for (int n = 0; n < 40; ++n) {
    SCOPED_TRACE(n);
    const LocalizedFrame& f = track.frames[n];
    if (n >= 20 && n <= 23) {
      EXPECT_FALSE(f.Found());
      EXPECT_EQ(f.person_index, -1);
    } else {
      ASSERT_TRUE(f.Found()) << LocalizationMissName(f.miss);
      EXPECT_EQ(f.box.left, box(n).left);
    }
  }
  EXPECT_EQ(track.frames[20].miss, LocalizationMiss::kNoPersonInRoi);
  EXPECT_EQ(track.frames[21].miss, LocalizationMiss::kNoPersonInRoi);
  EXPECT_EQ(track.frames[22].miss, LocalizationMiss::kBelowMinIou);
  EXPECT_EQ(track.frames[22].candidates, 1);
  EXPECT_NEAR(track.frames[22].iou, 300.0 / 10500.0, 1e-12);
  EXPECT_EQ(track.frames[23].miss, LocalizationMiss::kNoPersonInRoi);
  // Frame 24 is compared with the last box seen (frame 19), 10 px back.
  EXPECT_NEAR(track.frames[24].iou, 50.0 * 150 / (18000 - 50.0 * 150), 1e-12);
  EXPECT_EQ(track.NumFound(), 36);
}

TEST(LocalizePlayer, HintPicksItsPersonAndTracksBackward) {
  // Two people side by side, the hint over the right one in frame 5; the
  // target is not detected in frame 5 itself, so the start is missing and
  // both passes compare with the hint box.
  const PixelBox left{100, 100, 160, 250};
  const PixelBox right{175, 100, 235, 250};
  std::vector<PoseFrame> poses(10);
  for (int n = 0; n < 10; ++n) {
    poses[n].frame = n;
    poses[n].people.push_back(PersonIn(left));
    if (n != 5) poses[n].people.push_back(PersonIn(right));
  }
  const LocalizedTrack track = LocalizePlayer(poses, HintFor(right), 5);
  EXPECT_FALSE(track.frames[5].Found());
  // The left one's centre (x 130) lies outside the hint padded by 30 px
  // ([145, 265]).
  EXPECT_EQ(track.frames[5].miss, LocalizationMiss::kNoPersonInRoi);
  for (int n = 0; n < 10; ++n) {
    if (n == 5) continue;
    SCOPED_TRACE(n);
    ASSERT_TRUE(track.frames[n].Found());
    EXPECT_EQ(track.frames[n].person_index, 1);
  }
  // Hint over the left person instead.
  const LocalizedTrack other = LocalizePlayer(poses, HintFor(left), 5);
  for (int n = 0; n < 10; ++n) EXPECT_EQ(other.frames[n].person_index, 0);
}

TEST(LocalizePlayer, RoiRestrictsCandidates) {
  // The target jumps 35 px right in frame 1: IoU 25 * 150 / (18000 - 3750)
  // = 0.26 > theta_min, its centre 5 px outside the previous box.
  const PixelBox b0{100, 100, 160, 250};
  const PixelBox b1{135, 100, 195, 250};
  std::vector<PoseFrame> poses(2);
  poses[0] = {0, {PersonIn(b0)}};
  poses[1] = {1, {PersonIn(b1)}};
  const LocalizedTrack wide = LocalizePlayer(poses, b0, 0);
  ASSERT_TRUE(wide.frames[1].Found());
  EXPECT_NEAR(wide.frames[1].iou, 3750.0 / 14250.0, 1e-12);
  LocalizationOptions tight;
  tight.roi_padding_fraction = 0;  // only centres inside the previous box
  tight.roi_min_padding_px = 0;
  const LocalizedTrack narrow = LocalizePlayer(poses, b0, 0, tight);
  EXPECT_EQ(narrow.frames[1].miss, LocalizationMiss::kNoPersonInRoi);
  tight.roi_min_padding_px = 6;  // ... or up to 6 px outside it
  EXPECT_TRUE(LocalizePlayer(poses, b0, 0, tight).frames[1].Found());
}

TEST(LocalizePlayer, ExactTieIsAmbiguous) {
  // The estimator lists the same person twice.
  const PixelBox b{100, 100, 160, 250};
  std::vector<PoseFrame> poses(3);
  for (int n = 0; n < 3; ++n) {
    poses[n].frame = n;
    poses[n].people = {PersonIn(b)};
  }
  LocalizationOptions o;
  o.theta_max_iou = 1;  // so only the tie rule applies
  o.ties_ambiguous = true;
  poses[1].people.push_back(PersonIn(b));
  const LocalizedTrack track = LocalizePlayer(poses, HintFor(b), 0, o);
  EXPECT_TRUE(track.frames[0].Found());
  EXPECT_EQ(track.frames[1].miss, LocalizationMiss::kAmbiguous);
  EXPECT_TRUE(track.frames[2].Found());

  // The authors' rule: the first of the equal candidates.
  o.ties_ambiguous = false;
  const LocalizedTrack first = LocalizePlayer(poses, HintFor(b), 0, o);
  EXPECT_TRUE(first.frames[1].Found());
  EXPECT_EQ(first.frames[1].person_index, 0);
}

TEST(LocalizePlayer, PeopleWithoutABoxAreNoCandidates) {
  std::vector<PoseFrame> poses(1);
  PersonPose one_joint;
  Set(one_joint, CocoJoint::kRightHip, 130, 150);
  poses[0].people = {one_joint};
  const LocalizedTrack track = LocalizePlayer(poses, {100, 100, 160, 250}, 0);
  EXPECT_EQ(track.frames[0].miss, LocalizationMiss::kNoPersonInRoi);
  EXPECT_EQ(track.frames[0].candidates, 0);
}

TEST(LocalizePlayer, BadArgumentsAreInputErrors) {
  std::vector<PoseFrame> poses(3);
  for (int n = 0; n < 3; ++n) poses[n].frame = n;
  EXPECT_THAT(InputErrorText([&] {
                LocalizePlayer(poses, {0, 0, 10, 10}, 3);
              }),
              HasSubstr("LocalizePlayer: start_frame: must be a frame of the pose input [0, 3)"));
  EXPECT_THAT(InputErrorText([&] {
                LocalizePlayer({}, {0, 0, 10, 10}, 0);
              }),
              HasSubstr("start_frame"));
  EXPECT_THAT(InputErrorText([&] {
                LocalizePlayer(poses, {0, 0, 0, 10}, 0);
              }),
              HasSubstr("LocalizePlayer: start_box"));
  poses[2].frame = 7;
  EXPECT_THAT(InputErrorText([&] {
                LocalizePlayer(poses, {0, 0, 10, 10}, 0);
              }),
              HasSubstr("LocalizePlayer: poses[2].frame: must equal its index 2, got 7"));
  poses[2].frame = 2;
  LocalizationOptions o;
  o.theta_min_iou = -1;
  EXPECT_THAT(InputErrorText([&] {
                LocalizePlayer(poses, {0, 0, 10, 10}, 0, o);
              }),
              HasSubstr("LocalizationOptions.theta_min_iou"));
}

}  // namespace
}  // namespace lego

namespace lego {
namespace {

// A pitcher at the image's right edge, seen as a 4 px sliver in frames 0-4,
// steps fully into view from frame 5; the batter stands far away.
std::vector<PoseFrame> EdgeScene(bool second_big_person) {
  const PixelBox sliver{950, 230, 954, 295}, full{900, 228, 955, 296}, batter{80, 230, 120, 290};
  std::vector<PoseFrame> poses(10);
  for (int n = 0; n < 10; ++n) {
    poses[n].frame = n;
    poses[n].people.push_back(PersonIn(batter));
    poses[n].people.push_back(PersonIn(n < 5 ? sliver : full));
    if (second_big_person && n >= 5) poses[n].people.push_back(PersonIn({905, 225, 958, 300}));
  }
  return poses;
}

TEST(LocalizePlayer, ReacquiresATargetThatStepsIntoFullView) {
  const PixelBox sliver{950, 230, 954, 295};
  // IoU of the sliver with the full box: 4 * 65 / (55 * 68) = 0.07 < 0.1.
  EXPECT_LT(IntersectionOverUnion(sliver, {900, 228, 955, 296}), 0.1);
  // Either rule alone finds him: the widened sliver's IoU (see
  // SliverIouIsTakenOnWidenedBoxes), or the re-acquisition.
  LocalizationOptions both;
  both.reacquire_min_cover = 0.8;
  LocalizationOptions reacquire_only = both;
  reacquire_only.iou_min_aspect = 0;
  LocalizationOptions widen_only = both;
  widen_only.reacquire_min_cover = 0;
  for (const LocalizationOptions& o : {both, reacquire_only, widen_only}) {
    const LocalizedTrack t = LocalizePlayer(EdgeScene(false), sliver, 0, o);
    for (int n = 0; n < 10; ++n) {
      SCOPED_TRACE(n);
      ASSERT_TRUE(t.frames[n].Found());
      EXPECT_EQ(t.frames[n].person_index, 1);
    }
    EXPECT_NEAR(t.frames[5].box.left, 900, 1e-9);
  }
  // Both disabled, the paper's rule loses him for good.
  LocalizationOptions paper = reacquire_only;
  paper.reacquire_min_cover = 0;
  const LocalizedTrack lost = LocalizePlayer(EdgeScene(false), sliver, 0, paper);
  for (int n = 5; n < 10; ++n) {
    EXPECT_FALSE(lost.frames[n].Found()) << n;
    EXPECT_EQ(lost.frames[n].miss, LocalizationMiss::kBelowMinIou) << n;
  }
  // Two large people covering the sliver: re-acquisition makes no guess.
  const LocalizedTrack two = LocalizePlayer(EdgeScene(true), sliver, 0, reacquire_only);
  EXPECT_FALSE(two.frames[5].Found());
  EXPECT_EQ(two.frames[5].miss, LocalizationMiss::kAmbiguous);
  LocalizationOptions bad;
  bad.reacquire_min_growth = 0.5;
  EXPECT_THAT(InputErrorText([&] { bad.Check(); }), HasSubstr("reacquire_min_growth"));
}

// Frames 0 and 1 with one person each, whose TorsoLegBoxes are `a` and `b`.
std::vector<PoseFrame> TwoFrames(const PixelBox& a, const PixelBox& b) {
  std::vector<PoseFrame> poses(2);
  for (int n = 0; n < 2; ++n) {
    poses[n].frame = n;
    poses[n].people.push_back(PersonIn(n == 0 ? a : b));
  }
  return poses;
}

TEST(LocalizePlayer, SliverIouIsTakenOnWidenedBoxes) {
  // A pitcher cut by the image's right edge, 6 x 68 px, then 24 x 68 px as
  // he steps in. Plain IoU: 3 * 68 / ((6 + 24 - 3) * 68) = 0.11 and, 3 px
  // further, 0. Widened to 0.25 * 68 = 17 px about its centre, the sliver is
  // [946.5, 963.5] (the other is wider already): IoU 8.5 / 32.5.
  const PixelBox sliver{952, 230, 958, 298};
  std::vector<PoseFrame> poses = TwoFrames(sliver, {931, 230, 955, 298});
  const LocalizedTrack t = LocalizePlayer(poses, sliver, 0);
  ASSERT_TRUE(t.frames[1].Found());
  EXPECT_NEAR(t.frames[1].iou, 8.5 / 32.5, 1e-9);
  // 3 px further in: no plain overlap at all, widened 5.5 / 35.5.
  poses[1].people[0] = PersonIn({928, 230, 952, 298});
  LocalizationOptions plain;
  plain.iou_min_aspect = 0;
  plain.reacquire_min_cover = 0;
  EXPECT_FALSE(LocalizePlayer(poses, sliver, 0, plain).frames[1].Found());
  const LocalizedTrack widened = LocalizePlayer(poses, sliver, 0);
  ASSERT_TRUE(widened.frames[1].Found());
  EXPECT_NEAR(widened.frames[1].iou, 5.5 / 35.5, 1e-9);
  // Boxes already wider than 0.25 of their height keep their plain IoU.
  const PixelBox a{100, 100, 160, 250}, b{110, 100, 170, 250};
  EXPECT_NEAR(LocalizePlayer(TwoFrames(a, b), a, 0).frames[1].iou, IntersectionOverUnion(a, b),
              1e-12);
  LocalizationOptions bad;
  bad.iou_min_aspect = 1.5;
  EXPECT_THAT(InputErrorText([&] { bad.Check(); }), HasSubstr("iou_min_aspect"));
}

// `frames` frames of one person whose TorsoLegBox is box_at(n), except in
// frames first..last, where only his shoulders are found: at the box's top
// corners, 12 px apart in height.
template <class BoxAt>
std::vector<PoseFrame> ShouldersOnlyIn(const BoxAt& box_at, int frames, int first, int last) {
  std::vector<PoseFrame> poses(frames);
  for (int n = 0; n < frames; ++n) {
    poses[n].frame = n;
    const PixelBox box = box_at(n);
    PersonPose p = PersonIn(box);
    if (n >= first && n <= last) {
      p = PersonPose{};
      Set(p, CocoJoint::kRightShoulder, box.left, box.top);
      Set(p, CocoJoint::kLeftShoulder, box.right, box.top + 12);
    }
    poses[n].people.push_back(p);
  }
  return poses;
}

TEST(LocalizePlayer, APoseCutShortIsNotTheNextReference) {
  // The target (40 x 100 px) moves left 2 px a frame; in frame 2 the pose
  // estimator finds only his shoulders (a 40 x 12 box at the top, IoU 456 /
  // 4024 = 0.11 with frame 1's box: found). From that box the ROI (padding
  // 20 px) ends at y 132 and frame 3's centre (y 150) lies outside: with the
  // cut-short box as reference he is lost for good; kept at frame 1's box he
  // is found in every frame. Re-acquisition is off, so that this rule alone
  // is tested.
  auto box_at = [](int n) {
    const double left = 200 - 2.0 * n;
    return PixelBox{left, 100, left + 40, 200};
  };
  const std::vector<PoseFrame> poses = ShouldersOnlyIn(box_at, 6, 2, 2);
  LocalizationOptions kept;
  kept.reacquire_min_cover = 0;
  // Its 2 joints fail min_reference_joints, its 12 px keep_reference_height:
  // either rule alone keeps frame 1's box.
  LocalizationOptions joints_only = kept, height_only = kept;
  joints_only.keep_reference_height = 0;
  height_only.min_reference_joints = 2;
  for (const LocalizationOptions& o : {kept, joints_only, height_only}) {
    const LocalizedTrack t = LocalizePlayer(poses, box_at(0), 0, o);
    for (int n = 0; n < 6; ++n) EXPECT_TRUE(t.frames[n].Found()) << n;
    EXPECT_NEAR(t.frames[2].box.Height(), 12, 1e-9);
    EXPECT_NEAR(t.frames[2].iou, 456.0 / 4024, 1e-9);
  }
  LocalizationOptions every_box = kept;
  every_box.keep_reference_height = 0;
  every_box.min_reference_joints = 2;
  const LocalizedTrack lost = LocalizePlayer(poses, box_at(0), 0, every_box);
  EXPECT_TRUE(lost.frames[2].Found());
  for (int n = 3; n < 6; ++n) {
    EXPECT_FALSE(lost.frames[n].Found()) << n;
    EXPECT_EQ(lost.frames[n].miss, LocalizationMiss::kNoPersonInRoi) << n;
  }
  LocalizationOptions bad;
  bad.keep_reference_height = -0.5;
  EXPECT_THAT(InputErrorText([&] { bad.Check(); }), HasSubstr("keep_reference_height"));
  bad = {};
  bad.min_reference_joints = 1;
  EXPECT_THAT(InputErrorText([&] { bad.Check(); }), HasSubstr("min_reference_joints"));
}

// Frame n with the one person p.
PoseFrame FrameOf(int n, const PersonPose& p) {
  PoseFrame f;
  f.frame = n;
  f.people.push_back(p);
  return f;
}

TEST(LocalizePlayer, HisUpperHalfIsNotTheNextReference) {
  // A pitcher at the image's top strides toward the camera: his 20 x 50 px
  // torso-leg box moves down 3 px a frame. In frame 2 the pose estimator
  // finds his shoulders, a hip and the lifted knee (4 joints; a box 30 px
  // high, 0.6 of the reference); in frames 3-7 only his hips, knees and
  // ankles (from 0.45 of his height down: 27.5 px); from frame 8 all of him.
  // Kept at frame 1's box [23, 73] (keep_reference_height 0.75), frame n's
  // legs overlap it by 30.5 - 3 n rows: IoU 430 / 1120 = 0.38 at n = 3 down
  // to 190 / 1360 = 0.14 at n = 7, all found. With the upper half [26, 56]
  // as reference (0.5), the legs overlap it by 4.5 and 1.5 rows (IoU 0.085,
  // 0.027) and then lie below its ROI (y 11-71): frames 3-7 are missed, the
  // case of a sampled play where he was lost for the rest of it.
  auto box_at = [](int n) {
    const double top = 20 + 3.0 * n;
    return PixelBox{470, top, 490, top + 50};
  };
  std::vector<PoseFrame> poses;
  for (int n = 0; n < 10; ++n) {
    const PixelBox b = box_at(n);
    const double h = b.Height();
    PersonPose p;
    if (n == 2) {
      Set(p, CocoJoint::kRightShoulder, b.left, b.top);
      Set(p, CocoJoint::kLeftShoulder, b.right, b.top + 2);
      Set(p, CocoJoint::kRightHip, b.left + 4, b.top + 0.45 * h);
      Set(p, CocoJoint::kLeftKnee, b.right - 2, b.top + 0.6 * h);
    } else if (n >= 3 && n <= 7) {
      Set(p, CocoJoint::kRightHip, b.left, b.top + 0.45 * h);
      Set(p, CocoJoint::kLeftHip, b.right, b.top + 0.45 * h);
      Set(p, CocoJoint::kRightKnee, b.left + 2, b.top + 0.7 * h);
      Set(p, CocoJoint::kLeftKnee, b.right - 2, b.top + 0.7 * h);
      Set(p, CocoJoint::kRightAnkle, b.left, b.bottom);
      Set(p, CocoJoint::kLeftAnkle, b.right, b.bottom);
    } else {
      p = PersonIn(b);
    }
    poses.push_back(FrameOf(n, p));
  }
  LocalizationOptions kept;  // the default keep_reference_height
  kept.reacquire_min_cover = 0;
  kept.roi_padding_fraction = 0.5;  // the ROI this case was worked out with
  kept.roi_min_padding_px = 0;
  const LocalizedTrack t = LocalizePlayer(poses, box_at(0), 0, kept);
  for (int n = 0; n < 10; ++n) EXPECT_TRUE(t.frames[n].Found()) << n;
  EXPECT_NEAR(t.frames[2].box.Height(), 30, 1e-9);
  EXPECT_NEAR(t.frames[3].iou, 430.0 / 1120, 1e-9);
  EXPECT_NEAR(t.frames[7].iou, 190.0 / 1360, 1e-9);
  LocalizationOptions half = kept;
  half.keep_reference_height = 0.5;
  const LocalizedTrack lost = LocalizePlayer(poses, box_at(0), 0, half);
  EXPECT_TRUE(lost.frames[2].Found());
  for (int n = 3; n <= 7; ++n) EXPECT_FALSE(lost.frames[n].Found()) << n;
  EXPECT_EQ(lost.frames[3].miss, LocalizationMiss::kBelowMinIou);
  EXPECT_EQ(lost.frames[5].miss, LocalizationMiss::kNoPersonInRoi);
}

TEST(LocalizePlayer, APartOfHimIsMatchedAgainstTheLastPart) {
  // The target stands still (40 x 100 px). In frame 2 only his shoulders are
  // found (40 x 12 at the top: IoU 480 / 4000 = 0.12 with the reference,
  // found, but partial: not the reference). In frame 3 the shoulders are
  // found closer together (24 x 10 inside that box): IoU 240 / 4000 = 0.06
  // with the reference, missed; against frame 2's box 240 / 480 = 0.5.
  const PixelBox full{200, 100, 240, 200};
  std::vector<PoseFrame> poses;
  for (int n = 0; n < 6; ++n) {
    PersonPose p;
    if (n == 2) {
      Set(p, CocoJoint::kRightShoulder, 200, 100);
      Set(p, CocoJoint::kLeftShoulder, 240, 112);
    } else if (n == 3) {
      Set(p, CocoJoint::kRightShoulder, 208, 101);
      Set(p, CocoJoint::kLeftShoulder, 232, 111);
    } else {
      p = PersonIn(full);
    }
    poses.push_back(FrameOf(n, p));
  }
  LocalizationOptions o;
  o.reacquire_min_cover = 0;
  const LocalizedTrack t = LocalizePlayer(poses, full, 0, o);
  for (int n = 0; n < 6; ++n) EXPECT_TRUE(t.frames[n].Found()) << n;
  EXPECT_NEAR(t.frames[2].iou, 480.0 / 4000, 1e-9);
  EXPECT_NEAR(t.frames[3].iou, 0.5, 1e-9);
  EXPECT_NEAR(t.frames[4].iou, 1, 1e-9);  // the reference stayed the full box
  o.match_partial_pose = false;
  const LocalizedTrack plain = LocalizePlayer(poses, full, 0, o);
  EXPECT_FALSE(plain.frames[3].Found());
  EXPECT_EQ(plain.frames[3].miss, LocalizationMiss::kBelowMinIou);
  EXPECT_NEAR(plain.frames[3].iou, 240.0 / 4000, 1e-9);
  for (int n : {0, 1, 2, 4, 5}) EXPECT_TRUE(plain.frames[n].Found()) << n;
}

TEST(LocalizePlayer, APartialPoseMovesTheReferenceSideways) {
  // The target (40 x 100 px) walks right 4 px a frame; in frames 2-13 only
  // his shoulders are found (40 x 12 px, IoU 432 / 4048 = 0.107 with a
  // full box 4 px behind). Kept in place, frame 1's box no longer overlaps
  // him by frame 12 (44 px on); moved sideways with the shoulders it
  // follows him, and he is found in every frame.
  auto box_at = [](int n) {
    const double left = 200 + 4.0 * n;
    return PixelBox{left, 100, left + 40, 200};
  };
  const std::vector<PoseFrame> poses = ShouldersOnlyIn(box_at, 16, 2, 13);
  LocalizationOptions no_reacquire;
  no_reacquire.reacquire_min_cover = 0;
  const LocalizedTrack t = LocalizePlayer(poses, box_at(0), 0, no_reacquire);
  for (int n = 0; n < 16; ++n) EXPECT_TRUE(t.frames[n].Found()) << n;
  EXPECT_NEAR(t.frames[14].box.left, box_at(14).left, 1e-9);
  EXPECT_NEAR(t.frames[14].box.Height(), 100, 1e-9);
}

}  // namespace
}  // namespace lego
