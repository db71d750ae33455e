#include "sim/physics/bat_swing.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <string>

#include "tracker/core/input_error.h"
#include "tracker/core/units.h"

namespace lego {
namespace {

constexpr double kMph = 0.44704;  // m/s, exact
constexpr double kInch = 0.0254;

// Velocity of the bat point at fraction s, by our own central difference.
Eigen::Vector3d PointVelocity(const BatSwing& swing, double t, double s, double h = 1e-5) {
  return (swing.BatAt(t + h).PointAt(s) - swing.BatAt(t - h).PointAt(s)) / (2 * h);
}

SwingPlan PlanFor(BatterSide side) {
  SwingPlan p;
  p.side = side;
  if (side == BatterSide::kLeft) {
    p.target_m.x() = -p.target_m.x();
    p.pivot_m.x() = -p.pivot_m.x();
  }
  return p;
}

void ExpectThrowsNaming(const SwingPlan& plan, const std::string& field) {
  try {
    plan.Check();
    ADD_FAILURE() << "no InputError for " << field;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("SwingPlan." + field), std::string::npos) << e.what();
  }
}

TEST(BatState, SizeAndTaper) {
  EXPECT_NEAR(BatState::kLengthM, 0.8636, 1e-12);
  EXPECT_NEAR(2 * BatState::kBarrelRadiusM, 2.625 * kInch, 1e-12);
  const BatState bat;
  EXPECT_NEAR((bat.tip_m - bat.knob_m).norm(), BatState::kLengthM, 1e-12);
  EXPECT_DOUBLE_EQ(bat.RadiusAt(0.0), 0.012);
  EXPECT_DOUBLE_EQ(bat.RadiusAt(1.0), BatState::kBarrelRadiusM);
  EXPECT_DOUBLE_EQ(bat.RadiusAt(BatState::kSweetSpotS), BatState::kBarrelRadiusM);
  EXPECT_DOUBLE_EQ(bat.RadiusAt(-1.0), 0.012);  // clamped
  double prev = 0;
  for (int i = 0; i <= 100; ++i) {
    const double r = bat.RadiusAt(i / 100.0);
    EXPECT_GE(r, prev);
    prev = r;
  }
  // The sweet spot is 6 in from the head.
  EXPECT_NEAR((bat.tip_m - bat.SweetSpot()).norm(), 6 * kInch, 1e-12);
}

TEST(BatState, RotateKeepsLength) {
  BatState bat;
  bat.knob_m = {0.1, 0.2, 1.0};
  bat.tip_m = bat.knob_m + BatState::kLengthM * Eigen::Vector3d(1, 2, 3).normalized();
  const BatState r = RotateBat(bat, {0.3, -0.2, 0.5}, {0.2, 1, -0.4}, 1.3);
  EXPECT_NEAR((r.tip_m - r.knob_m).norm(), BatState::kLengthM, 1e-12);
  const BatState back = RotateBat(r, {0.3, -0.2, 0.5}, {0.2, 1, -0.4}, -1.3);
  EXPECT_LT((back.knob_m - bat.knob_m).norm(), 1e-12);
}

TEST(BatSwing, CheckNamesTheField) {
  SwingPlan p;
  EXPECT_NO_THROW(p.Check());
  SwingPlan bad = p;
  bad.duration_s = 0.01;
  ExpectThrowsNaming(bad, "duration_s");
  bad = p;
  bad.bat_speed_mph = std::nan("");
  ExpectThrowsNaming(bad, "bat_speed_mph");
  bad = p;
  bad.pivot_m = bad.target_m - Eigen::Vector3d(0.3, 0, 0);  // hands' radius would be negative
  ExpectThrowsNaming(bad, "pivot_m");
  bad = p;
  bad.load_end_s = bad.contact_time_s - bad.duration_s + 0.01;  // after the swing start
  ExpectThrowsNaming(bad, "load_end_s");
  bad = p;
  bad.hand_peak_phase = 0.5;
  ExpectThrowsNaming(bad, "hand_peak_phase");
  bad = p;
  bad.bat_sweep_deg = 120;
  bad.loaded_bat_lift_deg = 60;  // more than a 120 deg turn about the cone can lift (48.6)
  ExpectThrowsNaming(bad, "loaded_bat_lift_deg");
  bad = p;
  bad.bat_sweep_deg = 300;  // the bat would have to decelerate into contact
  bad.loaded_bat_lift_deg = 10;
  bad.duration_s = 0.1;
  ExpectThrowsNaming(bad, "bat_sweep_deg");
  EXPECT_THROW(BatSwing{bad}, InputError);
}

class BatSwingBothSides : public ::testing::TestWithParam<BatterSide> {};

TEST_P(BatSwingBothSides, MeetsThePlanAtContact) {
  const SwingPlan plan = PlanFor(GetParam());
  const BatSwing swing(plan);
  const double tc = swing.PlannedContactTime();
  EXPECT_DOUBLE_EQ(swing.SwingStart(), tc - plan.duration_s);
  // Sweet spot exactly on the target.
  EXPECT_LT((swing.BatAt(tc).SweetSpot() - plan.target_m).norm(), 1e-9);
  // Knob, sweet spot and pivot in a line, the knob between.
  const BatState b = swing.BatAt(tc);
  EXPECT_NEAR(((b.knob_m - plan.pivot_m).normalized() - b.Axis()).norm(), 0, 1e-9);
  // Sweet-spot speed and attack angle (our own finite difference).
  const Eigen::Vector3d v = PointVelocity(swing, tc, BatState::kSweetSpotS);
  EXPECT_NEAR(v.norm() / kMph, plan.bat_speed_mph, 0.01);
  const double attack = std::atan2(v.z(), std::hypot(v.x(), v.y())) * 180 / kPi;
  EXPECT_NEAR(attack, plan.attack_angle_deg, 0.01);
  // The head moves the same way (pure rotation of a radial bat) and toward the
  // pitcher.
  const Eigen::Vector3d v_tip = PointVelocity(swing, tc, 1.0);
  EXPECT_GT(v_tip.normalized().dot(v.normalized()), 1 - 1e-6);
  EXPECT_GT(v.y(), 0);
  EXPECT_NEAR(v.normalized().dot(b.Axis()), 0, 1e-6);  // perpendicular to the bat
}

TEST_P(BatSwingBothSides, RigidContinuousAndWhipping) {
  const SwingPlan plan = PlanFor(GetParam());
  const BatSwing swing(plan);
  const double ts = swing.SwingStart(), tc = swing.PlannedContactTime();
  double prev_omega = 0, peak_omega = 0, t_peak = 0;
  BatState prev = swing.BatAt(0.0);
  for (double t = 0.0; t < tc + 0.6; t += 1e-4) {
    const BatState b = swing.BatAt(t);
    ASSERT_NEAR((b.tip_m - b.knob_m).norm(), BatState::kLengthM, 1e-9) << t;
    // No jumps: the tip moves less than 60 m/s * dt.
    EXPECT_LT((b.tip_m - prev.tip_m).norm(), 60 * 1e-4) << t;
    prev = b;
    const double omega = swing.AngularSpeedAt(t);
    if (omega > peak_omega) peak_omega = omega, t_peak = t;
    if (t > ts + 1e-3 && t < tc - 1e-3) {
      EXPECT_GE(omega, prev_omega - 1e-6) << "angular speed must rise into contact, t=" << t;
    }
    prev_omega = omega;
  }
  EXPECT_NEAR(t_peak, tc, 2e-4);
  EXPECT_NEAR(peak_omega, swing.BatAngularSpeedAtContact(), 1e-3 * peak_omega);
  // Still before the load and at the swing start.
  EXPECT_LT(PointVelocity(swing, plan.load_begin_s - 0.05, 1.0).norm(), 1e-9);
  EXPECT_LT(PointVelocity(swing, ts, 1.0, 1e-6).norm(), 1e-3);
  // The load turns the bat back: it moves between load_begin and load_end.
  EXPECT_GT((swing.BatAt(plan.load_begin_s).tip_m - swing.BatAt(plan.load_end_s).tip_m).norm(),
            0.05);
}

TEST_P(BatSwingBothSides, HandsLeadTheHead) {
  const SwingPlan plan = PlanFor(GetParam());
  const BatSwing swing(plan);
  const Eigen::Vector3d e1 = swing.ContactBatDirection(), e2 = swing.ContactVelocityDirection();
  auto angle = [&](const Eigen::Vector3d& d) { return std::atan2(d.dot(e2), d.dot(e1)); };
  const double ts = swing.SwingStart(), tc = swing.PlannedContactTime();
  for (double t = ts + 0.5 * (tc - ts); t < tc - 0.005; t += 0.005) {
    const BatState b = swing.BatAt(t);
    EXPECT_GT(angle(b.knob_m - plan.pivot_m), angle(b.Axis())) << t;
  }
  // Loaded: bat tilted up behind the batter (the head above the hands, toward
  // the catcher).
  const BatState loaded = swing.BatAt(ts);
  EXPECT_GT(loaded.tip_m.z(), loaded.knob_m.z() + 0.3);
  EXPECT_LT(loaded.tip_m.y(), loaded.knob_m.y());
}

TEST_P(BatSwingBothSides, SwingLengthLikeStatcast) {
  // Statcast: the sweet spot travels ≈ 7.3 ft (5.9 - 8.7) from swing start to
  // contact.
  const BatSwing swing(PlanFor(GetParam()));
  double length = 0;
  Eigen::Vector3d prev = swing.BatAt(swing.SwingStart()).SweetSpot();
  for (double t = swing.SwingStart(); t <= swing.PlannedContactTime(); t += 1e-4) {
    const Eigen::Vector3d p = swing.BatAt(t).SweetSpot();
    length += (p - prev).norm();
    prev = p;
  }
  EXPECT_GT(length / 0.3048, 5.0);
  EXPECT_LT(length / 0.3048, 9.5);
}

INSTANTIATE_TEST_SUITE_P(BatSwingSides, BatSwingBothSides,
                         ::testing::Values(BatterSide::kRight, BatterSide::kLeft));

TEST(BatSwing, RightHanderTurnsCounterClockwise) {
  const BatSwing right(PlanFor(BatterSide::kRight));
  const BatSwing left(PlanFor(BatterSide::kLeft));
  EXPECT_GT(right.SwingNormal().z(), 0);
  EXPECT_LT(left.SwingNormal().z(), 0);
  // Mirror images of each other.
  for (double t : {0.3, 0.56, 0.62, 0.7, 0.8, 1.2}) {
    const BatState r = right.BatAt(t), l = left.BatAt(t);
    EXPECT_NEAR(r.tip_m.x(), -l.tip_m.x(), 1e-9);
    EXPECT_NEAR(r.tip_m.y(), l.tip_m.y(), 1e-9);
    EXPECT_NEAR(r.tip_m.z(), l.tip_m.z(), 1e-9);
  }
}

TEST(DroppedBat, FallsAndLiesOnTheGround) {
  const BatSwing swing(SwingPlan{});
  const double t0 = swing.PlannedContactTime() + 0.2;
  const DroppedBat bat(t0, swing.BatAt(t0), swing.PointVelocityAt(t0, 0.0),
                       swing.PointVelocityAt(t0, 1.0));
  EXPECT_GT(bat.GroundTime(), t0);
  EXPECT_GE(bat.RestTime(), bat.GroundTime());
  EXPECT_LT((bat.BatAt(t0).tip_m - swing.BatAt(t0).tip_m).norm(), 1e-12);
  BatState prev = bat.BatAt(t0);
  for (double t = t0; t < bat.RestTime() + 1.0; t += 1e-3) {
    const BatState b = bat.BatAt(t);
    ASSERT_NEAR((b.tip_m - b.knob_m).norm(), BatState::kLengthM, 1e-9) << t;
    EXPECT_GE(b.knob_m.z(), BatState::kKnobRadiusM - 1e-9) << t;
    EXPECT_GE(b.tip_m.z(), BatState::kBarrelRadiusM - 1e-9) << t;
    EXPECT_LT((b.tip_m - prev.tip_m).norm(), 0.05) << t;  // no jumps
    prev = b;
  }
  const BatState rest = bat.BatAt(bat.RestTime() + 5);
  EXPECT_NEAR(rest.knob_m.z(), BatState::kKnobRadiusM, 1e-6);
  EXPECT_NEAR(rest.tip_m.z(), BatState::kBarrelRadiusM, 1e-6);
}

}  // namespace
}  // namespace lego
