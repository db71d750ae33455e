#include "sim/physics/batted_ball.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <string>

#include "sim/physics/pitch_launch.h"
#include "tracker/core/input_error.h"
#include "tracker/core/units.h"

namespace lego {
namespace {

constexpr double kMph = 0.44704;  // m/s, exact
constexpr double kRho = 1.194;
const double kBallRadius = BallFlightOptions{}.ball_radius_m;

// A head-on contact on the sweet spot: bat point moving +y at `bat`, ball
// coming at it along -y at `ball` (m/s), line of centres tilted `tilt_deg`
// above +y (positive: the bat passes under the ball's centre).
BatBallContact HeadOn(double bat, double ball, double tilt_deg) {
  BatBallContact c;
  c.s = BatState::kSweetSpotS;
  c.bat_radius_m = BatState::kBarrelRadiusM;
  const double a = tilt_deg * kPi / 180;
  c.normal = Eigen::Vector3d(0, std::cos(a), std::sin(a));
  c.axis_point_m = Eigen::Vector3d(0, 0.7, 0.8);
  c.ball_m = c.axis_point_m + (kBallRadius + c.bat_radius_m) * c.normal;
  c.bat_velocity_m_s = Eigen::Vector3d(0, bat, 0);
  c.ball_velocity_m_s = Eigen::Vector3d(0, -ball, 0);
  return c;
}

TEST(BattedBall, OneDimensionalCollisionByHand) {
  // bat 30 m/s, ball -40 m/s, q = 0.2: 0.2 * 70 + 30 = 44 m/s.
  EXPECT_DOUBLE_EQ(ExitSpeedAlongNormal(30, -40, 0.2), 44.0);
  // A still bat: the ball bounces back at q times its speed.
  EXPECT_DOUBLE_EQ(ExitSpeedAlongNormal(0, -40, 0.2), 8.0);
  // The same through the full 3D model on a centred, spin-free contact.
  BattedBallOptions o;
  const BatBallExit e =
      ComputeBatBallExit(HeadOn(30, 40, 0), Eigen::Vector3d::Zero(), kBallRadius, o);
  EXPECT_NEAR(e.efficiency, 0.2, 1e-12);
  EXPECT_NEAR((e.velocity_m_s - Eigen::Vector3d(0, 44, 0)).norm(), 0, 1e-9);
  EXPECT_NEAR(e.exit_speed_mph, 44 / kMph, 1e-9);
  EXPECT_NEAR(e.launch_angle_deg, 0, 1e-9);
  EXPECT_NEAR(e.spray_angle_deg, 0, 1e-9);
  EXPECT_TRUE(e.fair);
  EXPECT_LT(e.spin_rad_s.norm(), 1e-9);
}

TEST(BattedBall, EfficiencyFallsOffTheSweetSpot) {
  BattedBallOptions o;
  EXPECT_DOUBLE_EQ(CollisionEfficiencyAt(BatState::kSweetSpotS, o), 0.2);
  double prev = 1;
  for (double s = BatState::kSweetSpotS; s >= 0; s -= 0.05) {
    const double q = CollisionEfficiencyAt(s, o);
    EXPECT_LE(q, prev);
    EXPECT_GE(q, o.min_efficiency);
    prev = q;
  }
  EXPECT_LT(CollisionEfficiencyAt(1.0, o), 0.2);
  EXPECT_DOUBLE_EQ(CollisionEfficiencyAt(0.0, o), o.min_efficiency);
}

TEST(BattedBall, UndercutLiftsAndBackspins) {
  BattedBallOptions o;
  double prev_launch = -90;
  for (double tilt : {-30.0, -15.0, 0.0, 15.0, 30.0}) {
    const BatBallExit e =
        ComputeBatBallExit(HeadOn(32, 38, tilt), Eigen::Vector3d::Zero(), kBallRadius, o);
    EXPECT_GT(e.launch_angle_deg, prev_launch) << tilt;
    prev_launch = e.launch_angle_deg;
    // Backspin for an undercut ball (Magnus ω × v lifts), topspin for an overcut one.
    const double lift = e.spin_rad_s.cross(e.velocity_m_s).z();
    if (tilt > 0) {
      EXPECT_GT(lift, 0) << tilt;
    }
    if (tilt < 0) {
      EXPECT_LT(lift, 0) << tilt;
    }
    // Off-centre hits are slower than the centred one (44.8 m/s here).
    if (tilt != 0) {
      EXPECT_LT(e.exit_speed_mph, (32 + 0.2 * 70) / kMph) << tilt;
    }
  }
  // No friction: the tangential velocity is kept, no spin is made.
  o.friction_share = 0;
  const BatBallExit e =
      ComputeBatBallExit(HeadOn(32, 38, 20), Eigen::Vector3d::Zero(), kBallRadius, o);
  EXPECT_LT(e.spin_rad_s.norm(), 1e-9);
}

TEST(BattedBall, SprayAngleAndFoulLines) {
  BattedBallOptions o;
  // Rotate the head-on contact about z: the ball leaves along the rotated +y.
  for (double yaw : {-60.0, -44.0, 0.0, 30.0, 44.0, 50.0, 120.0}) {
    BatBallContact c = HeadOn(32, 38, 0);
    const Eigen::Matrix3d r =
        Eigen::AngleAxisd(-yaw * kPi / 180, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    c.normal = r * c.normal;
    c.bat_velocity_m_s = r * c.bat_velocity_m_s;
    c.ball_velocity_m_s = r * c.ball_velocity_m_s;
    const BatBallExit e = ComputeBatBallExit(c, Eigen::Vector3d::Zero(), kBallRadius, o);
    EXPECT_NEAR(e.spray_angle_deg, yaw, 1e-9);
    EXPECT_EQ(e.fair, std::abs(yaw) <= 45) << yaw;
  }
}

TEST(BattedBall, GapByHand) {
  BatState bat;
  bat.knob_m = {0, 0, 1};
  bat.tip_m = {BatState::kLengthM, 0, 1};
  const BallBatGap g = BallBatGapAt({0.5, 0.1, 1}, 0.0366, bat);
  EXPECT_NEAR(g.s, 0.5 / BatState::kLengthM, 1e-12);
  EXPECT_NEAR(g.distance_m, 0.1, 1e-12);
  EXPECT_NEAR(g.gap_m, 0.1 - 0.0366 - bat.RadiusAt(g.s), 1e-12);
  // Beyond the tip: distance to the end point.
  const BallBatGap end = BallBatGapAt({BatState::kLengthM + 0.03, 0.04, 1}, 0.0366, bat);
  EXPECT_DOUBLE_EQ(end.s, 1.0);
  EXPECT_NEAR(end.distance_m, 0.05, 1e-12);
}

// A still bat laid across the pitch's path at the front of the plate, its
// axis `height_offset` below the ball's centre there.
BatMotionFn StillBatAcross(const BallFlight& pitch, double height_offset, double* t_cross) {
  *t_cross = *pitch.TimeAtY(0.6);
  const Eigen::Vector3d p = pitch.PositionAt(*t_cross);
  BatState bat;
  const Eigen::Vector3d sweet = p - Eigen::Vector3d(0, 0, height_offset);
  bat.knob_m = sweet - BatState::kSweetSpotS * BatState::kLengthM * Eigen::Vector3d::UnitX();
  bat.tip_m = bat.knob_m + BatState::kLengthM * Eigen::Vector3d::UnitX();
  return [bat](double) { return bat; };
}

// Independent brute force: smallest gap over a fine scan (own projection).
double MinGap(const BallFlight& pitch, const BatMotionFn& bat, double t0, double t1, double dt,
              double* t_first_negative) {
  double best = 1e9;
  *t_first_negative = -1;
  for (double t = t0; t <= t1; t += dt) {
    const BatState b = bat(t);
    const Eigen::Vector3d ball = pitch.PositionAt(t);
    const Eigen::Vector3d axis = b.tip_m - b.knob_m;
    const double s = std::clamp((ball - b.knob_m).dot(axis) / axis.squaredNorm(), 0.0, 1.0);
    const double gap = (ball - (b.knob_m + s * axis)).norm() - kBallRadius - b.RadiusAt(s);
    if (gap < 0 && *t_first_negative < 0) *t_first_negative = t;
    best = std::min(best, gap);
  }
  return best;
}

TEST(BattedBall, ContactIffTheyMeetInThreeD) {
  const BallFlight pitch = SimulatePitch(PitchSpec{}, kRho, BallFlightOptions{});
  for (double offset : {0.0, 0.03, 0.06, 0.069, 0.072, 0.09, -0.05}) {
    double t_cross = 0;
    const BatMotionFn bat = StillBatAcross(pitch, offset, &t_cross);
    double t_brute = -1;
    const double min_gap = MinGap(pitch, bat, t_cross - 0.01, t_cross + 0.01, 2e-6, &t_brute);
    const std::optional<BatBallContact> c =
        FindBatBallContact(pitch, bat, pitch.StartTime(), pitch.EndTime());
    EXPECT_EQ(c.has_value(), min_gap < 0) << offset << " min gap " << min_gap;
    double t_min = 0;
    EXPECT_NEAR(MinimumBallBatGap(pitch, bat, t_cross - 0.01, t_cross + 0.01, {}, &t_min), min_gap,
                1e-6)
        << offset;
    EXPECT_NEAR(t_min, t_cross, 1e-3) << offset;
    if (c) {
      EXPECT_NEAR(c->time_s, t_brute, 3e-6);
      const BallBatGap g = BallBatGapAt(pitch.PositionAt(c->time_s), kBallRadius, bat(0));
      EXPECT_LE(g.gap_m, 0);
      EXPECT_GT(g.gap_m, -1e-6);
      EXPECT_GT(BallBatGapAt(pitch.PositionAt(c->time_s - 1e-6), kBallRadius, bat(0)).gap_m, 0);
      EXPECT_NEAR(c->normal.norm(), 1, 1e-12);
      EXPECT_LT(c->bat_velocity_m_s.norm(), 1e-9);
    }
  }
}

TEST(BattedBall, CoarseScanStillFindsAGrazingTouch) {
  // Overlap of about 1 mm, lasting ~0.6 ms: between two samples 2 ms apart.
  const BallFlight pitch = SimulatePitch(PitchSpec{}, kRho, BallFlightOptions{});
  double t_cross = 0;
  const BatMotionFn bat =
      StillBatAcross(pitch, kBallRadius + BatState::kBarrelRadiusM - 0.001, &t_cross);
  ContactSearchOptions coarse;
  coarse.scan_step_s = 2e-3;
  coarse.time_tolerance_s = 1e-9;
  const std::optional<BatBallContact> c =
      FindBatBallContact(pitch, bat, t_cross - 0.0101, t_cross + 0.01, coarse);
  ASSERT_TRUE(c.has_value());
  EXPECT_NEAR(c->time_s, t_cross, 1e-3);
  ContactSearchOptions bad;
  bad.scan_step_s = 0;
  EXPECT_THROW(FindBatBallContact(pitch, bat, 0, 1, bad), InputError);
}

// A swing whose sweet spot meets the pitch's centre at the front of the plate.
BatSwing CentredSwing(const BallFlight& pitch, double bat_speed_mph, double* t_c) {
  *t_c = *pitch.TimeAtY(0.8);
  SwingPlan plan;
  plan.contact_time_s = *t_c;
  plan.target_m = pitch.PositionAt(*t_c);
  plan.pivot_m = plan.target_m + Eigen::Vector3d(-0.95, -0.25, 0.45);
  plan.bat_speed_mph = bat_speed_mph;
  plan.load_begin_s = *t_c - 0.45;
  plan.load_end_s = *t_c - 0.2;
  return BatSwing(plan);
}

TEST(BattedBall, CentredContactExitSpeedAndFlight) {
  for (double pitch_mph : {80.0, 88.0, 95.0}) {
    PitchSpec spec;
    spec.release_speed_mph = pitch_mph;
    const BallFlight pitch = SimulatePitch(spec, kRho, BallFlightOptions{});
    for (double bat_mph : {62.0, 70.0, 76.0}) {
      double t_c = 0;
      const BatSwing swing = CentredSwing(pitch, bat_mph, &t_c);
      const std::optional<BatBallContact> c = FindBatBallContact(
          pitch, [&](double t) { return swing.BatAt(t); }, pitch.StartTime(), pitch.EndTime());
      ASSERT_TRUE(c.has_value());
      EXPECT_NEAR(c->time_s, t_c, 3e-3);
      EXPECT_NEAR(c->s, BatState::kSweetSpotS, 0.03);
      const BattedBall hit = HitBall(*c, pitch);
      EXPECT_GE(hit.exit.exit_speed_mph, 80) << pitch_mph << " " << bat_mph;
      EXPECT_LE(hit.exit.exit_speed_mph, 110) << pitch_mph << " " << bat_mph;
      // The formula's value with the speeds along the line of centres.
      const double v_bat_n = c->bat_velocity_m_s.dot(c->normal);
      const double v_ball_n = c->ball_velocity_m_s.dot(c->normal);
      EXPECT_NEAR(hit.exit.velocity_m_s.dot(c->normal), v_bat_n + 0.2 * (v_bat_n - v_ball_n),
                  0.02 * v_bat_n);
      // The flight starts at the contact with the exit velocity and goes out.
      EXPECT_DOUBLE_EQ(hit.flight.StartTime(), c->time_s);
      EXPECT_LT((hit.flight.PositionAt(c->time_s) - c->ball_m).norm(), 1e-12);
      EXPECT_LT((hit.flight.VelocityAt(c->time_s) - hit.exit.velocity_m_s).norm(), 1e-9);
      EXPECT_GT(hit.flight.PositionAt(c->time_s + 1.0).y(), 15);
    }
  }
}

TEST(BattedBall, OptionsCheck) {
  BattedBallOptions o;
  EXPECT_NO_THROW(o.Check());
  o.friction_share = 1.5;
  try {
    o.Check();
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("BattedBallOptions.friction_share"), std::string::npos);
  }
  o = BattedBallOptions{};
  o.min_efficiency = 0.3;
  EXPECT_THROW(o.Check(), InputError);
}

}  // namespace
}  // namespace lego
