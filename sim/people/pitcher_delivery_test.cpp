#include "sim/people/pitcher_delivery.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "tests/support/coco_bones.h"
#include "tracker/core/input_error.h"

namespace lego {
namespace {

// Independent facts (official rules / Statcast, see shared/REFERENCE.md).
constexpr double kRubberY = 18.44;     // 60 ft 6 in
constexpr double kRubberTopZ = 0.254;  // 10 in
constexpr double kFt = 0.3048;

PitcherSpec Spec(int id, PitchingPosition pos, Hand hand, const std::string& type = "FF") {
  PitcherSpec s;
  s.pitcher_id = id;
  s.position = pos;
  s.hand = hand;
  s.height_m = 1.80 + 0.15 * ((id * 37) % 100) / 100.0;
  s.pitch_type = type;
  s.first_movement_time_s = 0.3;
  return s;
}

using test::RigidCocoBones;

TEST(PitcherStyle, DrawnStylesArePlausibleAndDeterministic) {
  double lo_ext = 9, hi_ext = 0, lo_slot = 99, hi_slot = 0;
  for (int id = 0; id < 300; ++id) {
    const PitcherStyle s = DrawPitcherStyle(77, id);
    EXPECT_NO_THROW(s.Check());
    EXPECT_GE(s.tempo, 0.85);
    EXPECT_LE(s.tempo, 1.2);
    EXPECT_GE(s.release_extension_m, 1.75);
    EXPECT_LE(s.release_extension_m, 2.15);
    EXPECT_GE(s.release_height_m, 1.6);
    EXPECT_LE(s.release_height_m, 1.95);
    EXPECT_GE(s.arm_slot_deg, 25);
    EXPECT_LE(s.arm_slot_deg, 75);
    lo_ext = std::min(lo_ext, s.release_extension_m);
    hi_ext = std::max(hi_ext, s.release_extension_m);
    lo_slot = std::min(lo_slot, s.arm_slot_deg);
    hi_slot = std::max(hi_slot, s.arm_slot_deg);
  }
  // The draws spread over their ranges.
  EXPECT_LT(lo_ext, 1.85);
  EXPECT_GT(hi_ext, 2.05);
  EXPECT_LT(lo_slot, 30);
  EXPECT_GT(hi_slot, 70);
  const PitcherStyle a = DrawPitcherStyle(77, 5), b = DrawPitcherStyle(77, 5);
  EXPECT_EQ(a.tempo, b.tempo);
  EXPECT_EQ(a.arm_slot_deg, b.arm_slot_deg);
  EXPECT_NE(DrawPitcherStyle(77, 6).arm_slot_deg, a.arm_slot_deg);
  EXPECT_NE(DrawPitcherStyle(78, 5).arm_slot_deg, a.arm_slot_deg);
}

TEST(PitcherStyle, CheckNamesTheField) {
  PitcherStyle s;
  s.arm_slot_deg = 120;
  try {
    s.Check();
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("arm_slot_deg"), std::string::npos);
  }
  s = PitcherStyle();
  s.tempo = std::nan("");
  EXPECT_THROW(s.Check(), InputError);
  PitcherSpec spec;
  spec.height_m = 3;
  try {
    PitcherDelivery d(spec, PitcherStyle(), 1);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("height_m"), std::string::npos);
  }
  spec = PitcherSpec();
  spec.pitch_type = "";
  EXPECT_THROW(PitcherDelivery(spec, PitcherStyle(), 1), InputError);
}

TEST(PitcherDelivery, BoneLengthsConstantEveryMillisecond) {
  for (const auto& [pos, hand] : {std::pair{PitchingPosition::kWindup, Hand::kRight},
                                  std::pair{PitchingPosition::kStretch, Hand::kLeft}}) {
    const PitcherDelivery d(Spec(3, pos, hand, "CU"), DrawPitcherStyle(1, 3), 9);
    const Pose3d ref = d.PoseAt(-1.0);
    for (double t = d.FirstMovementTime() - 0.2; t < d.ReleaseTime() + 1.2; t += 1e-3) {
      const Pose3d p = d.PoseAt(t);
      for (const auto& [a, b] : RigidCocoBones()) {
        ASSERT_NEAR((p[CocoIndex(a)] - p[CocoIndex(b)]).norm(),
                    (ref[CocoIndex(a)] - ref[CocoIndex(b)]).norm(), 1e-6)
            << "t=" << t << " bone " << CocoIndex(a) << "-" << CocoIndex(b);
      }
    }
    // And those lengths are the proportions'.
    const BodyProportions& bp = d.proportions();
    EXPECT_NEAR((ref[CocoIndex(CocoJoint::kLeftHip)] - ref[CocoIndex(CocoJoint::kLeftKnee)]).norm(),
                bp.Thigh(), 1e-9);
    EXPECT_NEAR(
        (ref[CocoIndex(CocoJoint::kRightElbow)] - ref[CocoIndex(CocoJoint::kRightWrist)]).norm(),
        bp.Forearm(), 1e-9);
  }
}

TEST(PitcherDelivery, EventsInOrderAndDurationsPerPosition) {
  double windup_lo = 9, windup_hi = 0, stretch_lo = 9, stretch_hi = 0;
  for (int id = 0; id < 200; ++id) {
    const PitcherStyle style = DrawPitcherStyle(2024, id);
    const PitcherDelivery w(Spec(id, PitchingPosition::kWindup, Hand::kRight), style, id);
    const PitcherDelivery s(Spec(id, PitchingPosition::kStretch, Hand::kRight), style, id);
    for (const PitcherDelivery* d : {&w, &s}) {
      EXPECT_DOUBLE_EQ(d->FirstMovementTime(), 0.3);
      EXPECT_LT(d->FirstMovementTime(), d->LegPeakTime()) << id;
      EXPECT_LT(d->LegPeakTime(), d->FootPlantTime()) << id;
      EXPECT_LT(d->FootPlantTime(), d->MaxExternalRotationTime()) << id;
      EXPECT_LT(d->MaxExternalRotationTime(), d->ReleaseTime()) << id;
      // Foot plant to release: MLB deliveries take about 0.13-0.18 s.
      EXPECT_GT(d->ReleaseTime() - d->FootPlantTime(), 0.11);
      EXPECT_LT(d->ReleaseTime() - d->FootPlantTime(), 0.20);
    }
    const double dw = w.ReleaseTime() - w.FirstMovementTime();
    const double ds = s.ReleaseTime() - s.FirstMovementTime();
    EXPECT_GE(dw, 0.9) << id;
    EXPECT_LE(dw, 1.6) << id;
    EXPECT_GE(ds, 0.65) << id;
    EXPECT_LE(ds, 1.15) << id;
    EXPECT_LT(ds, dw - 0.15) << id;
    windup_lo = std::min(windup_lo, dw), windup_hi = std::max(windup_hi, dw);
    stretch_lo = std::min(stretch_lo, ds), stretch_hi = std::max(stretch_hi, ds);
  }
  // Tempo spreads the durations.
  EXPECT_GT(windup_hi - windup_lo, 0.25);
  EXPECT_GT(stretch_hi - stretch_lo, 0.15);
}

TEST(PitcherDelivery, ReleasePointMatchesStyleAndReferenceNumbers) {
  const char* types[] = {"FF", "SI", "FC", "SL", "CU", "CH", "FS", "KC", "KN"};
  double mean_ext = 0, mean_z = 0, mean_x = 0;
  int n = 0;
  for (int id = 0; id < 200; ++id) {
    const PitcherStyle style = DrawPitcherStyle(7, id);
    const Hand hand = id % 4 == 0 ? Hand::kLeft : Hand::kRight;
    const PitcherDelivery d(Spec(id, PitchingPosition::kStretch, hand, types[id % 9]), style,
                            100 + id);
    const Eigen::Vector3d r = d.ReleasePoint();
    EXPECT_LT((r - d.BallInHand(d.ReleaseTime())).norm(), 1e-12);
    // y = rubber - extension, within the pitch type's and the pitch's small
    // variation (a few cm, breaking balls and knuckleballs release earlier).
    EXPECT_NEAR(kRubberY - r.y(), style.release_extension_m, 0.15) << id;
    EXPECT_GE(r.z(), 1.5) << id;
    EXPECT_LE(r.z(), 2.1) << id;
    EXPECT_NEAR(r.z(), style.release_height_m, 0.12) << id;
    // Throwing arm side: right-handers release at x < 0 (catcher's left).
    if (hand == Hand::kRight) {
      EXPECT_LT(r.x(), 0) << id;
      mean_x += r.x();
      ++n;
    } else {
      EXPECT_GT(r.x(), 0) << id;
    }
    EXPECT_LT(std::abs(r.x()), 1.2) << id;
    mean_ext += kRubberY - r.y();
    mean_z += r.z();
  }
  // Averages near the Statcast ones: extension ≈ 6-6.5 ft, height ≈ 5.8 ft,
  // right-handers' release_x a foot or two toward third.
  mean_ext /= 200, mean_z /= 200, mean_x /= n;
  EXPECT_GT(mean_ext, 5.7 * kFt);
  EXPECT_LT(mean_ext, 6.8 * kFt);
  EXPECT_GT(mean_z, 5.3 * kFt);
  EXPECT_LT(mean_z, 6.3 * kFt);
  EXPECT_LT(mean_x, -0.3 * kFt);
  EXPECT_GT(mean_x, -3.0 * kFt);
}

TEST(PitcherDelivery, OnlyTheThrowingArmExceeds40MetresPerSecondDuringAcceleration) {
  for (int id = 0; id < 12; ++id) {
    const Hand hand = id % 2 ? Hand::kLeft : Hand::kRight;
    const PitchingPosition pos = id % 3 ? PitchingPosition::kWindup : PitchingPosition::kStretch;
    const PitcherDelivery d(Spec(id, pos, hand, id % 2 ? "SL" : "FF"), DrawPitcherStyle(5, id), id);
    const int wrist =
        CocoIndex(hand == Hand::kRight ? CocoJoint::kRightWrist : CocoJoint::kLeftWrist);
    const int elbow =
        CocoIndex(hand == Hand::kRight ? CocoJoint::kRightElbow : CocoJoint::kLeftElbow);
    const double dt = 1e-3;
    Pose3d prev = d.PoseAt(d.FirstMovementTime() - 0.1);
    double arm_peak = 0;
    for (double t = d.FirstMovementTime() - 0.1 + dt; t < d.ReleaseTime() + 1.2; t += dt) {
      const Pose3d p = d.PoseAt(t);
      const bool accelerating = t >= d.MaxExternalRotationTime() && t <= d.ReleaseTime() + 0.02;
      for (int j = 0; j < kNumCocoJoints; ++j) {
        const double v = (p[j] - prev[j]).norm() / dt;
        if ((j == wrist || j == elbow) && accelerating) {
          arm_peak = std::max(arm_peak, v);
          EXPECT_LT(v, 60) << "t=" << t << " joint " << j;
        } else {
          ASSERT_LT(v, 40) << "id " << id << " t-release=" << t - d.ReleaseTime() << " joint " << j;
        }
      }
      prev = p;
    }
    // The hand really whips: the throwing wrist is fast during acceleration.
    EXPECT_GT(arm_peak, 25);
  }
}

TEST(PitcherDelivery, BallInHandIsContinuousAndFastAtRelease) {
  for (const Hand hand : {Hand::kRight, Hand::kLeft}) {
    const PitcherDelivery d(Spec(8, PitchingPosition::kWindup, hand), DrawPitcherStyle(3, 8), 4);
    Eigen::Vector3d prev = d.BallInHand(d.FirstMovementTime() - 0.1);
    for (double t = d.FirstMovementTime() - 0.1 + 1e-3; t <= d.ReleaseTime() + 1e-9; t += 1e-3) {
      const Eigen::Vector3d b = d.BallInHand(t);
      ASSERT_LT((b - prev).norm(), 0.06) << t;  // < 60 m/s over every millisecond
      prev = b;
    }
    // The ball stays within a hand's length of the wrist.
    const Pose3d pose = d.PoseAt(d.ReleaseTime());
    const int wrist =
        CocoIndex(hand == Hand::kRight ? CocoJoint::kRightWrist : CocoJoint::kLeftWrist);
    EXPECT_NEAR((d.ReleasePoint() - pose[wrist]).norm(), d.BallHoldDistance(), 1e-9);
    EXPECT_GT(d.BallHoldDistance(), 0.04);
    EXPECT_LT(d.BallHoldDistance(), 0.12);
    // At release the hand moves at ≈ 0.9 of a 94 mph fastball, toward home,
    // roughly along the line to the plate.
    const Eigen::Vector3d v = d.HandVelocityAtRelease();
    EXPECT_GT(v.norm(), 0.8 * 94 * 0.44704);
    EXPECT_LT(v.norm(), 1.0 * 94 * 0.44704);
    EXPECT_LT(v.y(), -0.95 * v.norm());
    const Eigen::Vector3d to_plate =
        (Eigen::Vector3d(0, 0.43, 0.75) - d.ReleasePoint()).normalized();
    EXPECT_GT(v.normalized().dot(to_plate), std::cos(0.15));
  }
}

TEST(PitcherDelivery, PivotFootOnRubberThenStrideFootPlanted) {
  for (int id = 0; id < 20; ++id) {
    const Hand hand = id % 2 ? Hand::kLeft : Hand::kRight;
    const PitchingPosition pos =
        id % 4 < 2 ? PitchingPosition::kWindup : PitchingPosition::kStretch;
    const PitcherDelivery d(Spec(id, pos, hand), DrawPitcherStyle(11, id), id);
    const double ankle_h = d.proportions().AnkleHeight();
    const int pivot =
        CocoIndex(hand == Hand::kRight ? CocoJoint::kRightAnkle : CocoJoint::kLeftAnkle);
    const int stride =
        CocoIndex(hand == Hand::kRight ? CocoJoint::kLeftAnkle : CocoJoint::kRightAnkle);
    // Pivot foot on the rubber (its front edge within a foot length, at the
    // rubber's height) from the set until well into the stride.
    const double stride_mid = 0.5 * (d.LegPeakTime() + d.FootPlantTime());
    for (double t = d.FirstMovementTime() - 0.2; t <= stride_mid; t += 1e-3) {
      const Eigen::Vector3d a = d.PoseAt(t)[pivot];
      ASSERT_NEAR(a.z(), kRubberTopZ + ankle_h, 1e-3) << "id " << id << " t=" << t;
      ASSERT_LT(std::abs(a.y() - kRubberY), 0.2) << id;
      ASSERT_LT(std::abs(a.x()), 0.35) << id;  // rubber is 24 in wide
    }
    // Stride foot fixed on the ground from foot plant to the end.
    const Eigen::Vector3d plant = d.PoseAt(d.FootPlantTime())[stride];
    EXPECT_LT(plant.y(), kRubberY - 0.6 * d.proportions().height_m);
    EXPECT_LT(plant.z(), kRubberTopZ + ankle_h - 0.01);  // the mound slopes down
    EXPECT_GT(plant.z(), ankle_h);
    for (double t = d.FootPlantTime(); t < d.ReleaseTime() + 1.5; t += 1e-3) {
      ASSERT_LT((d.PoseAt(t)[stride] - plant).norm(), 1e-3) << "id " << id << " t=" << t;
    }
    // Before the plant, the stride ankle was off the ground.
    EXPECT_GT(d.PoseAt(d.LegPeakTime())[stride].z(), plant.z() + 0.2);
  }
}

TEST(PitcherDelivery, FeetNeverGoBelowTheMound) {
  for (int id = 0; id < 10; ++id) {
    const PitchingPosition pos = id % 2 ? PitchingPosition::kWindup : PitchingPosition::kStretch;
    const PitcherDelivery d(Spec(id, pos, id % 3 ? Hand::kRight : Hand::kLeft),
                            DrawPitcherStyle(13, id), id);
    for (double t = d.FirstMovementTime(); t < d.ReleaseTime() + 1.5; t += 2e-3) {
      const Pose3d p = d.PoseAt(t);
      for (CocoJoint a : {CocoJoint::kLeftAnkle, CocoJoint::kRightAnkle}) {
        const Eigen::Vector3d v = p[CocoIndex(a)];
        // Rules: flat at 10 in to 6 in in front of the rubber, then 1 in/ft down.
        const double surface = std::clamp(
            kRubberTopZ - std::max(0.0, (kRubberY - 0.1524 - v.y()) / 12.0), 0.0, kRubberTopZ);
        ASSERT_GE(v.z(), surface + d.proportions().AnkleHeight() - 1e-6) << t;
      }
    }
  }
}

TEST(PitcherDelivery, StillInTheSetAndLegHighestAtLegPeak) {
  for (const PitchingPosition pos : {PitchingPosition::kWindup, PitchingPosition::kStretch}) {
    const PitcherStyle style = DrawPitcherStyle(21, 4);
    const PitcherDelivery d(Spec(4, pos, Hand::kRight), style, 5);
    const Pose3d set = d.PoseAt(d.FirstMovementTime());
    for (double t = d.FirstMovementTime() - 1.0; t <= d.FirstMovementTime(); t += 0.01) {
      const Pose3d p = d.PoseAt(t);
      for (int j = 0; j < kNumCocoJoints; ++j) ASSERT_LT((p[j] - set[j]).norm(), 1e-12);
    }
    // Moving right after the first movement.
    const Pose3d after = d.PoseAt(d.FirstMovementTime() + 0.1);
    double moved = 0;
    for (int j = 0; j < kNumCocoJoints; ++j) moved = std::max(moved, (after[j] - set[j]).norm());
    EXPECT_GT(moved, 0.01);
    // The stride knee is highest at the leg peak.
    const int knee = CocoIndex(CocoJoint::kLeftKnee);
    const double peak_z = d.PoseAt(d.LegPeakTime())[knee].z();
    for (double t = d.FirstMovementTime(); t < d.ReleaseTime() + 1; t += 1e-3) {
      ASSERT_LE(d.PoseAt(t)[knee].z(), peak_z + 1e-9) << t;
    }
    // Knee height at the peak ≈ leg_lift_height (windup) of the height above
    // the mound, lower in the stretch.
    const double lift = (peak_z - kRubberTopZ) / d.proportions().height_m;
    if (pos == PitchingPosition::kWindup) {
      EXPECT_NEAR(lift, style.leg_lift_height, 0.06);
    } else {
      EXPECT_LT(lift, style.leg_lift_height - 0.05);
      EXPECT_GT(lift, 0.3);
    }
  }
}

TEST(PitcherDelivery, LeftHanderIsTheMirrorImage) {
  const PitcherStyle style = DrawPitcherStyle(3, 9);
  const PitcherDelivery r(Spec(9, PitchingPosition::kWindup, Hand::kRight), style, 17);
  const PitcherDelivery l(Spec(9, PitchingPosition::kWindup, Hand::kLeft), style, 17);
  EXPECT_DOUBLE_EQ(r.ReleaseTime(), l.ReleaseTime());
  auto mirror_joint = [](int j) {
    const std::string name(kCocoJointNames[j]);
    std::string other = name;
    if (name.rfind("right_", 0) == 0) other = "left_" + name.substr(6);
    if (name.rfind("left_", 0) == 0) other = "right_" + name.substr(5);
    for (int k = 0; k < kNumCocoJoints; ++k) {
      if (kCocoJointNames[k] == other) return k;
    }
    return -1;
  };
  for (double t = 0; t < r.ReleaseTime() + 1; t += 0.013) {
    const Pose3d a = r.PoseAt(t), b = l.PoseAt(t);
    for (int j = 0; j < kNumCocoJoints; ++j) {
      const Eigen::Vector3d m = b[mirror_joint(j)];
      ASSERT_LT((a[j] - Eigen::Vector3d(-m.x(), m.y(), m.z())).norm(), 1e-9) << t << " " << j;
    }
  }
  EXPECT_NEAR(r.ReleasePoint().x(), -l.ReleasePoint().x(), 1e-9);
}

TEST(PitcherDelivery, DeterministicAndVariesWithSeedAndPitchType) {
  const PitcherStyle style = DrawPitcherStyle(8, 2);
  const PitcherDelivery a(Spec(2, PitchingPosition::kStretch, Hand::kRight), style, 31);
  const PitcherDelivery b(Spec(2, PitchingPosition::kStretch, Hand::kRight), style, 31);
  const PitcherDelivery c(Spec(2, PitchingPosition::kStretch, Hand::kRight), style, 32);
  EXPECT_EQ(a.ReleaseTime(), b.ReleaseTime());
  EXPECT_EQ(a.PoseAt(0.9)[CocoIndex(CocoJoint::kRightWrist)],
            b.PoseAt(0.9)[CocoIndex(CocoJoint::kRightWrist)]);
  EXPECT_NE(a.ReleasePoint(), c.ReleasePoint());
  // Pitch-to-pitch variation is small.
  EXPECT_LT((a.ReleasePoint() - c.ReleasePoint()).norm(), 0.15);
  EXPECT_LT(std::abs(a.ReleaseTime() - c.ReleaseTime()), 0.1);
  // Pitch types change the arm action a little: not identical, not far apart.
  const PitcherDelivery ff(Spec(2, PitchingPosition::kStretch, Hand::kRight, "FF"), style, 31);
  for (const char* type : {"CU", "SL", "CH"}) {
    const PitcherDelivery o(Spec(2, PitchingPosition::kStretch, Hand::kRight, type), style, 31);
    const double dp = (o.ReleasePoint() - ff.ReleasePoint()).norm();
    EXPECT_GT(dp + std::abs(o.ReleaseTime() - ff.ReleaseTime()), 0.005) << type;
    EXPECT_LT(dp, 0.25) << type;
    EXPECT_LT(std::abs(o.ReleaseTime() - ff.ReleaseTime()), 0.02) << type;
  }
  // Curveballs come from a slightly higher slot, sliders from a lower one:
  // the angle of shoulder -> ball above horizontal at release.
  auto slot = [](const PitcherDelivery& d) {
    const Eigen::Vector3d v =
        d.ReleasePoint() - d.PoseAt(d.ReleaseTime())[CocoIndex(CocoJoint::kRightShoulder)];
    return std::atan2(v.z(), std::abs(v.x()));
  };
  const PitcherDelivery cu(Spec(2, PitchingPosition::kStretch, Hand::kRight, "CU"), style, 31);
  const PitcherDelivery sl(Spec(2, PitchingPosition::kStretch, Hand::kRight, "SL"), style, 31);
  EXPECT_GT(slot(cu), slot(ff));
  EXPECT_LT(slot(sl), slot(ff));
  EXPECT_LT(cu.HandVelocityAtRelease().norm(), ff.HandVelocityAtRelease().norm());
}

}  // namespace
}  // namespace lego
