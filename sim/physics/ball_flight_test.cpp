#include "sim/physics/ball_flight.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <string>

#include "sim/physics/air_density.h"
#include "tracker/core/input_error.h"
#include "tracker/core/units.h"

namespace lego {
namespace {

constexpr double kG = 9.80665;
constexpr double kFt = 0.3048;
constexpr double kMph = 0.44704;

BallFlightOptions Vacuum() {
  BallFlightOptions o;
  o.drag = false;
  o.magnus = false;
  return o;
}

TEST(BallFlight, VacuumFollowsTheAnalyticParabola) {
  const Eigen::Vector3d p0(0.1, 18.0, 1.8), v0(1.0, -40.0, 3.0);
  const Eigen::Vector3d g(0, 0, -kG);
  const Eigen::Vector3d spin(-200.0, 30.0, 10.0);  // ignored without Magnus.
  const double t0 = 0.25;
  const BallFlight f = BallFlight::Integrate(t0, p0, v0, spin, 1.2, Vacuum());
  for (double dt : {0.0, 1e-5, 0.0123456, 0.1, 0.23456789, 0.4, 0.5}) {
    const Eigen::Vector3d want = p0 + v0 * dt + 0.5 * g * dt * dt;
    EXPECT_LT((f.PositionAt(t0 + dt) - want).norm(), 1e-6) << "dt " << dt;
    EXPECT_LT((f.VelocityAt(t0 + dt) - (v0 + g * dt)).norm(), 1e-6) << "dt " << dt;
  }
  // y is linear in time: y = 0.4318 at (18 - 0.4318) / 40 s.
  const auto t_plate = f.TimeAtY(0.4318);
  ASSERT_TRUE(t_plate.has_value());
  EXPECT_NEAR(*t_plate - t0, (18.0 - 0.4318) / 40.0, 1e-9);
  EXPECT_FALSE(f.TimeAtY(18.5).has_value());
  // Held still before the launch.
  EXPECT_EQ(f.PositionAt(t0 - 1.0), p0);
  EXPECT_EQ(f.VelocityAt(t0 - 1.0), Eigen::Vector3d::Zero());
}

TEST(BallFlight, StopsOnTheGroundAtTheAnalyticTime) {
  BallFlightOptions o = Vacuum();
  o.stop_below_y_m = -100;
  const Eigen::Vector3d p0(0, 18, 1.8), v0(0, -30, 2);
  const BallFlight f = BallFlight::Integrate(0.0, p0, v0, Eigen::Vector3d::Zero(), 1.2, o);
  // z(t) = r: 1.8 + 2 t - g/2 t² = r.
  const double r = o.ball_radius_m;
  const double t_ground = (2.0 + std::sqrt(4.0 + 2.0 * kG * (1.8 - r))) / kG;
  EXPECT_EQ(f.stop_reason(), BallFlight::StopReason::kGround);
  EXPECT_NEAR(f.EndTime(), t_ground, 1e-9);
  EXPECT_NEAR(f.PositionAt(f.EndTime() + 5.0).z(), r, 1e-9);
  EXPECT_NEAR(f.PositionAt(f.EndTime() + 5.0).y(), 18 - 30 * t_ground, 1e-8);
  EXPECT_EQ(f.VelocityAt(f.EndTime() + 1.0), Eigen::Vector3d::Zero());
}

TEST(BallFlight, StopsBelowStopYAndAtMaxDuration) {
  BallFlightOptions o = Vacuum();
  o.stop_below_y_m = -2.0;
  const BallFlight f =
      BallFlight::Integrate(1.0, {0, 18, 1.0}, {0, -40, 5.0}, Eigen::Vector3d::Zero(), 1.2, o);
  EXPECT_EQ(f.stop_reason(), BallFlight::StopReason::kBelowStopY);
  EXPECT_NEAR(f.EndTime(), 1.0 + 20.0 / 40.0, 1e-9);
  o.max_duration_s = 0.1;
  const BallFlight g =
      BallFlight::Integrate(1.0, {0, 18, 1.0}, {0, -40, 5.0}, Eigen::Vector3d::Zero(), 1.2, o);
  EXPECT_EQ(g.stop_reason(), BallFlight::StopReason::kMaxDuration);
  EXPECT_DOUBLE_EQ(g.EndTime(), 1.1);
}

TEST(BallFlight, InterpolationMatchesAFinerIntegration) {
  // Oracle: the same flight integrated with a 10x finer RK4 step has samples at
  // times between the coarse samples; the interpolant must agree there.
  const Eigen::Vector3d p0(-0.5, 16.76, 1.8), v0(1.0, -41.0, -1.0);
  const Eigen::Vector3d spin(-230.0, 0.0, 40.0);
  BallFlightOptions coarse, fine;
  fine.time_step_s = 1e-5;
  const BallFlight a = BallFlight::Integrate(0.0, p0, v0, spin, 1.194, coarse);
  const BallFlight b = BallFlight::Integrate(0.0, p0, v0, spin, 1.194, fine);
  double worst_p = 0, worst_v = 0;
  for (size_t k = 3; k + 1 < b.samples().size(); k += 37) {
    const BallFlight::Sample& s = b.samples()[k];
    worst_p = std::max(worst_p, (a.PositionAt(s.t_s) - s.p_m).norm());
    worst_v = std::max(worst_v, (a.VelocityAt(s.t_s) - s.v_m_s).norm());
  }
  EXPECT_LT(worst_p, 1e-9);
  EXPECT_LT(worst_v, 1e-7);
}

TEST(BallFlight, MagnusDoesNoWork) {
  // Drag off, Magnus on: speed² + 2 g z is conserved.
  BallFlightOptions o;
  o.drag = false;
  const Eigen::Vector3d p0(0, 18, 1.8), v0(2, -38, 1);
  const Eigen::Vector3d spin(-150, 80, 120);
  const BallFlight f = BallFlight::Integrate(0, p0, v0, spin, 1.194, o);
  const double e0 = v0.squaredNorm() + 2 * kG * p0.z();
  double worst = 0;
  for (const auto& s : f.samples()) {
    worst = std::max(worst, std::abs(s.v_m_s.squaredNorm() + 2 * kG * s.p_m.z() - e0) / e0);
  }
  EXPECT_LT(worst, 1e-6);
  // ... and Magnus did bend the flight (it is not a parabola).
  const double t = 0.3;
  const Eigen::Vector3d parabola = p0 + v0 * t + 0.5 * Eigen::Vector3d(0, 0, -kG) * t * t;
  EXPECT_GT((f.PositionAt(t) - parabola).norm(), 0.05);
}

TEST(BallFlight, AccelerationMatchesNathanCoefficients) {
  // Hand-computed oracle from REFERENCE.md's c0 in feet: 90 mph, 2200 rpm pure
  // backspin at 1.194 kg/m³.
  const double v = 90 * kMph, omega = 2200 * 2 * kPi / 60;
  BallFlightOptions o;
  const Eigen::Vector3d a = BallFlight::Acceleration({0, -v, 0}, {-omega, 0, 0}, 1.194, o);
  // c0 = 0.07182 ρ[lb/ft³] per ft (5.125 oz, 9.125 in ball).
  const double c0_per_m = 0.07182 * (1.194 * 0.0624279606) / kFt;
  const double cd = 0.3008 + 0.0292 * 2.2;
  const double s = o.ball_radius_m * omega / v;
  const double cl = 1.120 * s / (0.583 + 2.333 * s);
  EXPECT_NEAR(a.y(), c0_per_m * cd * v * v, 1e-3 * c0_per_m * cd * v * v);
  EXPECT_NEAR(a.z() + kG, c0_per_m * cl * v * v, 1e-3 * c0_per_m * cl * v * v);
  EXPECT_NEAR(a.x(), 0.0, 1e-12);
}

// REFERENCE.md sanity numbers: 90 mph / 2200 rpm pure backspin from y = 54 ft,
// z = 5.8 ft at the reference weather (1.194 kg/m³): 0.419 s to y = 17/12 ft,
// 81.7 mph there, ≈ 20 in Magnus rise versus the same launch without Magnus.
// The reference gives no launch angle. Launched horizontally the ball crosses
// the plate at 4.7 ft and arrives 0.3 mph slower than the reference (it drops
// 0.5 m less, so gravity gives back less speed); launched 2° down it crosses at
// 2.9 ft, mid strike zone, and matches all three numbers to 0.1 %, which is
// evidently the reference's setup. Both must be within 3 %.
TEST(BallFlight, NathanSanityNumbers) {
  const double rho = AirDensityKgPerM3(Weather{});
  const Eigen::Vector3d p0(0, 54 * kFt, 5.8 * kFt);
  const Eigen::Vector3d backspin(-2200 * 2 * kPi / 60, 0, 0);
  const double plate_y = 17.0 / 12.0 * kFt;
  for (double angle_deg : {0.0, -2.0}) {
    const double a = angle_deg * kPi / 180;
    const Eigen::Vector3d v0 = 90 * kMph * Eigen::Vector3d(0, -std::cos(a), std::sin(a));
    BallFlightOptions o;
    const BallFlight f = BallFlight::Integrate(0, p0, v0, backspin, rho, o);
    o.magnus = false;
    const BallFlight no_magnus = BallFlight::Integrate(0, p0, v0, backspin, rho, o);
    const auto t = f.TimeAtY(plate_y);
    const auto t_no_magnus = no_magnus.TimeAtY(plate_y);
    ASSERT_TRUE(t.has_value());
    ASSERT_TRUE(t_no_magnus.has_value());
    const double speed_mph = f.VelocityAt(*t).norm() / kMph;
    const double rise_in = (f.PositionAt(*t).z() - no_magnus.PositionAt(*t_no_magnus).z()) / 0.0254;
    std::printf(
        "[sanity] launch %.1f deg, rho %.4f kg/m^3: time to plate %.4f s, speed %.2f mph, "
        "Magnus rise %.2f in, crossing z %.2f ft\n",
        angle_deg, rho, *t, speed_mph, rise_in, f.PositionAt(*t).z() / kFt);
    EXPECT_NEAR(*t, 0.419, 0.03 * 0.419) << angle_deg;
    EXPECT_NEAR(speed_mph, 81.7, 0.03 * 81.7) << angle_deg;
    EXPECT_NEAR(rise_in, 20.0, 0.03 * 20.0) << angle_deg;
  }
}

TEST(BallFlight, CheckNamesTheField) {
  BallFlightOptions o;
  o.time_step_s = -1e-4;
  try {
    o.Check();
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("time_step_s"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("> 0"), std::string::npos) << e.what();
  }
  o = BallFlightOptions{};
  o.ball_mass_kg = 0;
  EXPECT_THROW(o.Check(), InputError);
  EXPECT_THROW(BallFlight::Integrate(0, {0, 18, 1}, {0, -40, 0}, Eigen::Vector3d::Zero(), -1.0,
                                     BallFlightOptions{}),
               InputError);
}

}  // namespace
}  // namespace lego
